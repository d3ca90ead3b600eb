# One gtest executable per *_test.cpp file, each registered with ctest.
file(GLOB HYBRIDTRAV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${HYBRIDTRAV_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE hybridtrav::core GTest::gtest_main Threads::Threads)
  hybridtrav_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS cpp)
endforeach()
