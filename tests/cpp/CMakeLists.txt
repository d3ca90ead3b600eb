# One gtest executable per *_test.cpp file, each registered with ctest. Files named *concurrency*
# also carry the label "concurrency": those are the ones run under ThreadSanitizer.
file(GLOB HYBRIDTRAV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${HYBRIDTRAV_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE hybridtrav::core GTest::gtest_main Threads::Threads)
  hybridtrav_set_warnings(${name})
  set(labels cpp)
  if(name MATCHES "concurrency")
    list(APPEND labels concurrency)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "${labels}")
endforeach()
