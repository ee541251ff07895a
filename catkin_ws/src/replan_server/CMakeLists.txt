cmake_minimum_required(VERSION 3.10)
project(replan_server)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp replan_msgs replan_core replan_control replan_ros geometry_msgs
                                        visualization_msgs diagnostic_msgs)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES replan_server
  CATKIN_DEPENDS roscpp replan_msgs replan_core replan_control
)

# ---- ROS-free server logic: validation, the controller timeline and its buffer mirror. ----
file(GLOB SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(replan_server SHARED ${SERVER_SOURCES})
target_include_directories(replan_server PUBLIC include)
target_include_directories(replan_server SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
target_link_libraries(replan_server PUBLIC ${catkin_LIBRARIES})
target_compile_options(replan_server PRIVATE ${REPLAN_WARNINGS})
add_dependencies(replan_server ${catkin_EXPORTED_TARGETS})

# ---- The node (thin). ----
add_executable(server src/node/server_node.cpp)
target_link_libraries(server replan_server ${catkin_LIBRARIES})
target_compile_options(server PRIVATE ${REPLAN_WARNINGS})
add_dependencies(server ${catkin_EXPORTED_TARGETS})

install(TARGETS replan_server LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS server RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/replan_server/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# ---- Tests: test/test_*.cpp -> plain gtest; test/*.test -> rostests of the node. ----
# The parameter docs' check reads and (REPLAN_WRITE_PARAMETER_DOCS=1) writes docs/PARAMETERS.md.
set_source_files_properties(test/test_server_parameter_docs.cpp PROPERTIES COMPILE_DEFINITIONS
                            REPLAN_PARAMETER_DOCS="${CMAKE_CURRENT_SOURCE_DIR}/../../../docs/PARAMETERS.md")
replan_add_tests(LINK replan_server)
