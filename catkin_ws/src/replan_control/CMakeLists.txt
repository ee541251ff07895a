cmake_minimum_required(VERSION 3.10)
project(replan_control)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp replan_msgs replan_core replan_ros geometry_msgs sensor_msgs
                                        diagnostic_msgs rosgraph_msgs)
find_package(Eigen3 REQUIRED)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES replan_control replan_control_ros
  CATKIN_DEPENDS roscpp replan_msgs replan_core replan_ros geometry_msgs diagnostic_msgs
)

# ---- ROS-free controller library: buffer, hand-over, loop, statistics, robot interface, stabilizer hook. ----
file(GLOB CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(replan_control SHARED ${CONTROL_SOURCES})
target_include_directories(replan_control PUBLIC include)
target_include_directories(replan_control SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
target_link_libraries(replan_control PUBLIC ${catkin_LIBRARIES} Threads::Threads)
target_compile_options(replan_control PRIVATE ${REPLAN_WARNINGS})
add_dependencies(replan_control ${catkin_EXPORTED_TARGETS})

# ---- ROS glue of the controller: its message conversions, the topic robot interface, the lockstep clock (the
# shared ROS seam, replan_ros, comes through catkin). ----
file(GLOB CONTROL_ROS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/ros/*.cpp)
add_library(replan_control_ros SHARED ${CONTROL_ROS_SOURCES})
target_link_libraries(replan_control_ros PUBLIC replan_control ${catkin_LIBRARIES})
target_compile_options(replan_control_ros PRIVATE ${REPLAN_WARNINGS})
add_dependencies(replan_control_ros ${catkin_EXPORTED_TARGETS})

# ---- The node (thin). ----
add_executable(controller src/node/controller_node.cpp)
target_link_libraries(controller replan_control_ros)
target_compile_options(controller PRIVATE ${REPLAN_WARNINGS})

# ---- Benchmarks: benchmark/<name>.cpp -> bench_<name>, print JSON. ----
replan_add_benchmarks(LINK replan_control)

install(TARGETS replan_control replan_control_ros LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS controller RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/replan_control/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# ---- Tests: test/test_*.cpp -> plain gtest; test/*.test -> rostests of the node. ----
# The parameter docs' check reads and (REPLAN_WRITE_PARAMETER_DOCS=1) writes docs/PARAMETERS.md.
set_source_files_properties(test/test_control_parameter_docs.cpp PROPERTIES COMPILE_DEFINITIONS
                            REPLAN_PARAMETER_DOCS="${CMAKE_CURRENT_SOURCE_DIR}/../../../docs/PARAMETERS.md")
replan_add_tests(LINK replan_control)
