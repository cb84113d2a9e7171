# The ROS 1 adapter: outside libmmvo, which stays ROS-free.
#   mmvo_ros   rosbag recordings as SequenceReaders, synthetic sequences written as bags, and the
#              conversions between ROS messages and MMVO's frame, camera and IMU types.
add_library(mmvo_ros STATIC
  src/bag_records.cc
  src/message_bounds.cc
  src/bag_sequence.cc
  src/bag_writer.cc
  src/message_conversion.cc)
target_include_directories(mmvo_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mmvo_ros PUBLIC mmvo::mmvo mmvo_ros1::bag PRIVATE spdlog::spdlog)
target_compile_options(mmvo_ros PRIVATE -Wall -Wextra -Wno-unused-parameter)
add_library(mmvo::ros ALIAS mmvo_ros)

#   mmvo_ros_node  the front-end node's logic (FrontEndNode); mmvo_node is its executable.
add_library(mmvo_ros_node STATIC src/front_end_node.cc)
target_link_libraries(mmvo_ros_node PUBLIC mmvo_ros mmvo_ros1::node)
target_compile_options(mmvo_ros_node PRIVATE -Wall -Wextra -Wno-unused-parameter)
add_executable(mmvo_node node/mmvo_node.cc)
target_link_libraries(mmvo_node PRIVATE mmvo_ros_node)
install(TARGETS mmvo_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The catkin layout as well, so that roslaunch finds the node (see package.xml).
install(TARGETS mmvo_node RUNTIME DESTINATION lib/mmvo)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mmvo)
install(DIRECTORY launch DESTINATION ${CMAKE_INSTALL_DATADIR}/mmvo)
# roslaunch looks for nodes only in prefixes that carry catkin's marker file.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/catkin_marker "")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/catkin_marker DESTINATION . RENAME .catkin)
