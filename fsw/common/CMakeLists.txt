# Fixed-size linear algebra types and small numeric helpers (header only).
add_library(spinhold_fsw_common INTERFACE)
target_include_directories(spinhold_fsw_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_fsw_common INTERFACE Eigen3::Eigen)
