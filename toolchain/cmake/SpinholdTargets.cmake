# Build rules shared by every spinhold target.
#
# spinhold_warnings(target)       warnings as errors on project code
# spinhold_flight_rules(target)   flight-code rules: no exceptions, no RTTI (fsw/ and the task)
# spinhold_fsw_library(name SOURCES ... [DEPENDS ...])  a flight library under fsw/

set(SPINHOLD_WARNINGS
    -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wdouble-promotion -Werror)
# clang's -Wconversion includes -Wsign-conversion, GCC's (for C++) does not: the same set on both.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  list(APPEND SPINHOLD_WARNINGS -Wno-sign-conversion)
endif()

function(spinhold_warnings target)
  target_compile_options(${target} PRIVATE ${SPINHOLD_WARNINGS})
endfunction()

function(spinhold_flight_rules target)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti)
endfunction()

# Flight library: static, includes relative to the repository root ("fsw/x/y.hpp"),
# compiled with the flight rules. Eigen is used with fixed sizes only.
function(spinhold_fsw_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC Eigen3::Eigen ${ARG_DEPENDS})
  spinhold_warnings(${name})
  spinhold_flight_rules(${name})
endfunction()
