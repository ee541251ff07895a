cmake_minimum_required(VERSION 3.10)
project(replan_bullet_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp replan_msgs replan_core replan_ros sensor_msgs geometry_msgs std_msgs
                                        visualization_msgs tf2_ros rosgraph_msgs)
find_package(Eigen3 REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's BulletConfig.cmake has a broken relative include dir; its pkg-config file is right. Double precision:
# contact forces and the CoP are read back from the solver and single precision makes them noisy.
find_package(Bullet REQUIRED)  # presence and version; the libraries and flags come from pkg-config below
pkg_check_modules(BULLET REQUIRED bullet-float64)
find_package(assimp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES replan_bullet_sim
  CATKIN_DEPENDS replan_msgs replan_core
)

# ---- ROS-free simulation library: src/*.cpp (src/node/ excluded). ----
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(replan_bullet_sim SHARED ${SIM_SOURCES})
# The library is ROS-free: it links replan_core only, not roscpp.
target_include_directories(replan_bullet_sim PUBLIC include ${replan_core_INCLUDE_DIRS})
target_include_directories(replan_bullet_sim SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR}
                           ${ASSIMP_INCLUDE_DIRS})
target_compile_options(replan_bullet_sim PUBLIC ${BULLET_CFLAGS_OTHER})
target_compile_options(replan_bullet_sim PRIVATE ${REPLAN_WARNINGS})
target_link_libraries(replan_bullet_sim PUBLIC ${replan_core_LIBRARIES} ${BULLET_LIBRARIES} ${ASSIMP_LIBRARIES})
add_dependencies(replan_bullet_sim ${catkin_EXPORTED_TARGETS})

# ---- The thin ROS node. ----
file(GLOB NODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/node/*.cpp)
if(NODE_SOURCES)
  add_executable(bullet_sim ${NODE_SOURCES})
  target_include_directories(bullet_sim PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(bullet_sim replan_bullet_sim ${catkin_LIBRARIES})
  target_compile_options(bullet_sim PRIVATE ${REPLAN_WARNINGS})
  add_dependencies(bullet_sim ${catkin_EXPORTED_TARGETS})
  install(TARGETS bullet_sim RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# ---- Benchmarks: benchmark/<name>.cpp -> bench_<name>, print JSON. Not tests. ----
replan_add_benchmarks(LINK replan_bullet_sim)

install(TARGETS replan_bullet_sim LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/replan_bullet_sim/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# ---- Tests: test/test_*.cpp -> plain gtest; test/*.test -> rostests of the node. ----
# The parameter docs' check reads and (REPLAN_WRITE_PARAMETER_DOCS=1) writes docs/PARAMETERS.md.
set_source_files_properties(test/test_sim_parameter_docs.cpp PROPERTIES COMPILE_DEFINITIONS
                            REPLAN_PARAMETER_DOCS="${CMAKE_CURRENT_SOURCE_DIR}/../../../docs/PARAMETERS.md")
replan_add_tests(LINK replan_bullet_sim DEFINITIONS REPLAN_SIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
