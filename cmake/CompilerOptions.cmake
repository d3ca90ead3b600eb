# Warnings and sanitizers for the project's own targets (never for third-party code).

function(hybridtrav_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
    if(HYBRIDTRAV_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  elseif(MSVC)
    target_compile_options(${target} PRIVATE /W4)
  endif()
endfunction()

option(HYBRIDTRAV_WARNINGS_AS_ERRORS "Treat warnings in project code as errors" OFF)

if(HYBRIDTRAV_SANITIZER STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(HYBRIDTRAV_SANITIZER STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT HYBRIDTRAV_SANITIZER STREQUAL "")
  message(FATAL_ERROR "HYBRIDTRAV_SANITIZER must be '', 'address' or 'thread', got '${HYBRIDTRAV_SANITIZER}'")
endif()
