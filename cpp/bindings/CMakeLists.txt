# The thin pybind11 layer: module hybridtrav._core. One bind_*.cpp file per bound concept.
file(GLOB HYBRIDTRAV_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_core ${HYBRIDTRAV_BINDING_SOURCES})
target_link_libraries(_core PRIVATE hybridtrav::core)
hybridtrav_set_warnings(_core)
if(HYBRIDTRAV_PYTHON_INPLACE)
  # Development: the module lands beside the Python sources, which the venv imports directly.
  set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_SOURCE_DIR}/python/hybridtrav)
endif()
install(TARGETS _core LIBRARY DESTINATION hybridtrav COMPONENT python)
