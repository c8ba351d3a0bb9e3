# toml++ as the ground tools use it (toml.hpp): Debian's headers, the parser compiled here with
# the project's assertion hooks instead of libtomlplusplus.so (which is not linked).
get_target_property(_toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
add_library(spinhold_toml STATIC toml.cpp)
target_include_directories(spinhold_toml PUBLIC ${PROJECT_SOURCE_DIR} ${_toml_include})
spinhold_warnings(spinhold_toml)
# toml++ 3.3.0's formatter casts log10 of a float below 1 to size_t (toml_formatter.inl:94,
# undefined for the negative result) when it weighs a value for layout. The library's own code
# is built without that one check under the sanitizers; the project's code keeps it.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
  target_compile_options(spinhold_toml PRIVATE -fno-sanitize=float-cast-overflow)
endif()
