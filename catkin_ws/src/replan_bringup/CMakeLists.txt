cmake_minimum_required(VERSION 3.10)
project(replan_bringup)
find_package(catkin REQUIRED)
catkin_package()
install(DIRECTORY launch config scenarios DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# rostests of the launch files and bringup nodes: test/*.test.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*.test)
  foreach(t ${ROSTESTS})
    add_rostest(${t})
  endforeach()
endif()

# The rviz view test's frame counter: preloaded into rviz, it logs every glXSwapBuffers (test/src/frame_counter.c).
if(CATKIN_ENABLE_TESTING)
  add_library(replan_frame_counter MODULE test/src/frame_counter.c)
  target_link_libraries(replan_frame_counter ${CMAKE_DL_LIBS})
  set_target_properties(replan_frame_counter PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib)
endif()
