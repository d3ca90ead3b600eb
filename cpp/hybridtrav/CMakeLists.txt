# The C++ core library. Sources are collected from src/ so that a new concept is one new file pair.
file(GLOB HYBRIDTRAV_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hybridtrav_core ${HYBRIDTRAV_CORE_SOURCES})
add_library(hybridtrav::core ALIAS hybridtrav_core)
set_target_properties(hybridtrav_core PROPERTIES
  EXPORT_NAME core
  OUTPUT_NAME hybridtrav
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_features(hybridtrav_core PUBLIC cxx_std_17)
target_include_directories(hybridtrav_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hybridtrav_core
  PUBLIC Eigen3::Eigen
  PRIVATE ${PCL_LIBRARIES} opencv_core opencv_imgproc)
target_include_directories(hybridtrav_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
hybridtrav_set_warnings(hybridtrav_core)

# The risk layers' per-row loops select with floating-point comparisons and take square roots; under
# -ftrapping-math and -fmath-errno (the defaults) GCC will not if-convert such selects, nor inline a
# square root without a branch to the errno-setting library call, and leaves the loops scalar.
# Nothing here reads the floating-point exception flags or errno, so the results are the same; the
# loops then vectorise.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(
    src/geometric_uncertainty.cpp src/uncertainty_windows.cpp src/lethal_definition_rows.cpp src/risk_prior_cells.cpp
    src/gaussian_tail_rows.cpp src/risk_fusion.cpp src/risk_class_model.cpp src/filter_step_on_demand.cpp
    PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno")
endif()
