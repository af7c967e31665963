<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>loglo_ros</name>
  <version>0.1.0</version>
  <description>Live tip-over monitoring of hydraulic mobile manipulators (placeholder, completed in issue 4)</description>
  <maintainer email="loglo_ros@example.invalid">loglo_ros developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>rclpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
