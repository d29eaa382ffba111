cmake_minimum_required(VERSION 3.8)
project(usv_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(sensor_msgs REQUIRED)
find_package(diagnostic_msgs REQUIRED)

# Keep this list in step with msgs/src/usv.rs (the test msgs/tests/msg_files.rs checks it).
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/AisTarget.msg"
  "msg/AlarmAck.msg"
  "msg/Alert.msg"
  "msg/AlertCondition.msg"
  "msg/AlertList.msg"
  "msg/CgState.msg"
  "msg/CommandAuthority.msg"
  "msg/CommandResult.msg"
  "msg/ControlCommand.msg"
  "msg/ControlStatus.msg"
  "msg/CurrentEstimate.msg"
  "msg/Depth.msg"
  "msg/GnssVelocity.msg"
  "msg/Heading.msg"
  "msg/HeadingOrder.msg"
  "msg/HullPoint.msg"
  "msg/LinkPeer.msg"
  "msg/NmeaSentence.msg"
  "msg/Route.msg"
  "msg/RouteWaypoint.msg"
  "msg/Rudder.msg"
  "msg/RudderOrder.msg"
  "msg/SensorHealth.msg"
  "msg/SensorStream.msg"
  "msg/ShoreHeartbeat.msg"
  "msg/TrackDeviation.msg"
  "msg/TrafficPicture.msg"
  "msg/TrafficTarget.msg"
  "msg/Trajectory.msg"
  "msg/TrajectoryPoint.msg"
  "msg/TrajectorySegment.msg"
  "msg/TurnPlan.msg"
  "msg/VesselHeartbeat.msg"
  "msg/WaterCurrent.msg"
  "msg/WaterSpeed.msg"
  "msg/Wind.msg"
  DEPENDENCIES builtin_interfaces std_msgs sensor_msgs diagnostic_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
