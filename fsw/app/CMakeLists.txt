# The flight binary: thin wiring of the task (fsw/) and the board support (bsp/).
if(NOT TARGET spinhold_fsw_task)
  return()
endif()
add_executable(spinhold-fsw main.cpp)
target_include_directories(spinhold-fsw PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold-fsw PRIVATE spinhold_fsw_task spinhold_fsw_rategroup spinhold_bsp)
target_compile_definitions(spinhold-fsw PRIVATE SPINHOLD_VERSION="${PROJECT_VERSION}")
spinhold_warnings(spinhold-fsw)
spinhold_flight_rules(spinhold-fsw)
if(CMAKE_CROSSCOMPILING)
  # On the target a requested real-time priority must be granted (bsp fails hard).
  target_compile_definitions(spinhold-fsw PRIVATE SPINHOLD_RT_REQUIRED=1)
endif()
