<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>loglo_ros</name>
  <version>0.1.0</version>
  <description>
    Live tip-over monitoring of hydraulic mobile manipulators (the Caterpillar 215B
    excavator-based log-loader of Abo-Shanab and Sepehri): a hybrid simulator with hydraulics,
    base tipping and impacts, a stability monitor (edge moments, energy stability,
    Force-Angle) publishing margins, warnings and diagnostics, keyboard teleoperation and a
    scenario player. Runs on rclpy or on an embedded ROS 2 runtime over Cyclone DDS.
  </description>
  <maintainer email="loglo_ros@example.invalid">loglo_ros developers</maintainer>
  <license>Apache-2.0</license>

  <!-- Nodes and message packages (imported through loglo_ros.ros when rclpy is present) -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <!-- Launch files, visualisation -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz2</exec_depend>
  <!-- The numerical core -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <!-- numba compiles the hydraulic model and its RODAS integrator (loglo_ros/model/kernels.py,
       rodas.py); Ubuntu 24.04 ships python3-numba, or `pip install numba` -->
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- Plots and progress bars of the offline runner (loglo-ros scenario run) -->
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>

  <test_depend>ament_copyright</test_depend>
  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>launch_testing</test_depend>
  <test_depend>launch_testing_ros</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
