# toml++ as the ground tools use it (toml.hpp): Debian's headers, the parser compiled here with
# the project's assertion hooks instead of libtomlplusplus.so (which is not linked).
get_target_property(_toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
add_library(spinhold_toml STATIC toml.cpp)
target_include_directories(spinhold_toml PUBLIC ${PROJECT_SOURCE_DIR} ${_toml_include})
spinhold_warnings(spinhold_toml)
