cmake_minimum_required(VERSION 3.10)
project(replan_ros)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp replan_core replan_msgs geometry_msgs std_msgs diagnostic_msgs)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES replan_ros
  CATKIN_DEPENDS roscpp replan_core replan_msgs geometry_msgs std_msgs diagnostic_msgs
)

# ---- The ROS seam every node links: log sink, parameter reader, header checks, shared conversions. ----
file(GLOB ROS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(replan_ros SHARED ${ROS_SOURCES})
target_include_directories(replan_ros PUBLIC include)
target_include_directories(replan_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
target_link_libraries(replan_ros PUBLIC ${catkin_LIBRARIES})
target_compile_options(replan_ros PRIVATE ${REPLAN_WARNINGS})
add_dependencies(replan_ros ${catkin_EXPORTED_TARGETS})

install(TARGETS replan_ros LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/replan_ros/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# ---- Tests: test/test_*.cpp -> plain gtest (roscpp types, no master). ----
replan_add_tests(LINK replan_ros)
