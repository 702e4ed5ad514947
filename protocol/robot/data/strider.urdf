<?xml version="1.0"?>
<!-- Generated from strider.toml by protocol.robot.urdf; do not edit, run `strider urdf`. -->
<robot name="strider">
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="6.5"/>
      <inertia ixx="0.0530833333333" ixy="0" ixz="0" iyy="0.0340166666667" iyz="0" izz="0.0541666666667"/>
    </inertial>
    <visual><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><box size="0.18 0.26 0.16"/></geometry></visual>
    <collision><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><box size="0.18 0.26 0.16"/></geometry></collision>
  </link>
  <link name="torso">
    <inertial>
      <origin xyz="-0.05 0 0.09" rpy="0 0 0"/>
      <mass value="10.6"/>
      <inertia ixx="0.19" ixy="0" ixz="0" iyy="0.15" iyz="0" izz="0.12"/>
    </inertial>
    <visual><origin xyz="0 0 0.18" rpy="0 0 0"/><geometry><box size="0.2 0.3 0.32"/></geometry></visual>
    <collision><origin xyz="0 0 0.18" rpy="0 0 0"/><geometry><box size="0.2 0.3 0.32"/></geometry></collision>
    <visual><origin xyz="0 0 0.39" rpy="0 0 0"/><geometry><box size="0.12 0.12 0.1"/></geometry></visual>
    <collision><origin xyz="0 0 0.39" rpy="0 0 0"/><geometry><box size="0.12 0.12 0.1"/></geometry></collision>
  </link>
  <link name="right_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.0005475" ixy="0" ixz="0" iyy="0.0005475" iyz="0" izz="0.00072"/>
    </inertial>
    <visual><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></visual>
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>
  <link name="right_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00122416666667" ixy="0" ixz="0" iyy="0.00157083333333" iyz="0" izz="0.00140833333333"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.09 0.07 0.08"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.09 0.07 0.08"/></geometry></collision>
  </link>
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="4.1"/>
      <inertia ixx="0.0400775" ixy="0" ixz="0" iyy="0.0394966666667" iyz="0" izz="0.00495416666667"/>
    </inertial>
    <visual><origin xyz="0 0 -0.15" rpy="0 0 0"/><geometry><box size="0.08 0.09 0.3"/></geometry></visual>
    <collision><origin xyz="0 0 -0.15" rpy="0 0 0"/><geometry><box size="0.08 0.09 0.3"/></geometry></collision>
  </link>
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <mass value="2.95"/>
      <inertia ixx="0.0263533333333" ixy="0" ixz="0" iyy="0.0259845833333" iyz="0" izz="0.00277791666667"/>
    </inertial>
    <visual><origin xyz="0 0 -0.15" rpy="0 0 0"/><geometry><box size="0.07 0.08 0.3"/></geometry></visual>
    <collision><origin xyz="0 0 -0.15" rpy="0 0 0"/><geometry><box size="0.07 0.08 0.3"/></geometry></collision>
  </link>
  <link name="right_ankle_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00018375" ixy="0" ixz="0" iyy="0.0001575" iyz="1.60734892388e-21" izz="0.00018375"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.03" length="0.06"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.03" length="0.06"/></geometry></collision>
  </link>
  <link name="right_ankle_roll_link">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00111583333333" ixy="0" ixz="0" iyy="0.00111583333333" iyz="0" izz="0.00138666666667"/>
    </inertial>
    <visual><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><box size="0.08 0.08 0.06"/></geometry></visual>
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><box size="0.08 0.08 0.06"/></geometry></collision>
  </link>
  <link name="right_foot">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000325" ixy="0" ixz="0" iyy="0.0010225" iyz="0" izz="0.0013025"/>
    </inertial>
    <visual><origin xyz="0 0 -0.015" rpy="0 0 0"/><geometry><box size="0.2 0.11 0.03"/></geometry></visual>
    <collision><origin xyz="0 0 -0.015" rpy="0 0 0"/><geometry><box size="0.2 0.11 0.03"/></geometry></collision>
  </link>
  <link name="left_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.0005475" ixy="0" ixz="0" iyy="0.0005475" iyz="0" izz="0.00072"/>
    </inertial>
    <visual><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></visual>
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>
  <link name="left_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00122416666667" ixy="0" ixz="0" iyy="0.00157083333333" iyz="0" izz="0.00140833333333"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.09 0.07 0.08"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.09 0.07 0.08"/></geometry></collision>
  </link>
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="4.1"/>
      <inertia ixx="0.0400775" ixy="0" ixz="0" iyy="0.0394966666667" iyz="0" izz="0.00495416666667"/>
    </inertial>
    <visual><origin xyz="0 0 -0.15" rpy="0 0 0"/><geometry><box size="0.08 0.09 0.3"/></geometry></visual>
    <collision><origin xyz="0 0 -0.15" rpy="0 0 0"/><geometry><box size="0.08 0.09 0.3"/></geometry></collision>
  </link>
  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <mass value="2.95"/>
      <inertia ixx="0.0263533333333" ixy="0" ixz="0" iyy="0.0259845833333" iyz="0" izz="0.00277791666667"/>
    </inertial>
    <visual><origin xyz="0 0 -0.15" rpy="0 0 0"/><geometry><box size="0.07 0.08 0.3"/></geometry></visual>
    <collision><origin xyz="0 0 -0.15" rpy="0 0 0"/><geometry><box size="0.07 0.08 0.3"/></geometry></collision>
  </link>
  <link name="left_ankle_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00018375" ixy="0" ixz="0" iyy="0.0001575" iyz="1.60734892388e-21" izz="0.00018375"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.03" length="0.06"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.03" length="0.06"/></geometry></collision>
  </link>
  <link name="left_ankle_roll_link">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00111583333333" ixy="0" ixz="0" iyy="0.00111583333333" iyz="0" izz="0.00138666666667"/>
    </inertial>
    <visual><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><box size="0.08 0.08 0.06"/></geometry></visual>
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><box size="0.08 0.08 0.06"/></geometry></collision>
  </link>
  <link name="left_foot">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000325" ixy="0" ixz="0" iyy="0.0010225" iyz="0" izz="0.0013025"/>
    </inertial>
    <visual><origin xyz="0 0 -0.015" rpy="0 0 0"/><geometry><box size="0.2 0.11 0.03"/></geometry></visual>
    <collision><origin xyz="0 0 -0.015" rpy="0 0 0"/><geometry><box size="0.2 0.11 0.03"/></geometry></collision>
  </link>
  <link name="right_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.0002728125" ixy="0" ixz="0" iyy="0.000275625" iyz="-1.7221595613e-22" izz="0.0002728125"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.035" length="0.06"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.035" length="0.06"/></geometry></collision>
  </link>
  <link name="right_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="0.000389583333333" ixy="0" ixz="0" iyy="0.000389583333333" iyz="0" izz="0.00033"/>
    </inertial>
    <visual><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.07"/></geometry></visual>
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.07"/></geometry></collision>
  </link>
  <link name="right_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00390625" ixy="0" ixz="0" iyy="0.00390625" iyz="0" izz="0.0006125"/>
    </inertial>
    <visual><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.18"/></geometry></visual>
    <collision><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.18"/></geometry></collision>
  </link>
  <link name="right_forearm">
    <inertial>
      <origin xyz="0 0 -0.09" rpy="0 0 0"/>
      <mass value="0.75"/>
      <inertia ixx="0.00349375" ixy="0" ixz="0" iyy="0.00349375" iyz="0" izz="0.0003375"/>
    </inertial>
    <visual><origin xyz="0 0 -0.11" rpy="0 0 0"/><geometry><cylinder radius="0.03" length="0.22"/></geometry></visual>
    <collision><origin xyz="0 0 -0.11" rpy="0 0 0"/><geometry><cylinder radius="0.03" length="0.22"/></geometry></collision>
  </link>
  <link name="left_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.0002728125" ixy="0" ixz="0" iyy="0.000275625" iyz="-1.7221595613e-22" izz="0.0002728125"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.035" length="0.06"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.035" length="0.06"/></geometry></collision>
  </link>
  <link name="left_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="0.000389583333333" ixy="0" ixz="0" iyy="0.000389583333333" iyz="0" izz="0.00033"/>
    </inertial>
    <visual><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.07"/></geometry></visual>
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.07"/></geometry></collision>
  </link>
  <link name="left_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00390625" ixy="0" ixz="0" iyy="0.00390625" iyz="0" izz="0.0006125"/>
    </inertial>
    <visual><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.18"/></geometry></visual>
    <collision><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.18"/></geometry></collision>
  </link>
  <link name="left_forearm">
    <inertial>
      <origin xyz="0 0 -0.09" rpy="0 0 0"/>
      <mass value="0.75"/>
      <inertia ixx="0.00349375" ixy="0" ixz="0" iyy="0.00349375" iyz="0" izz="0.0003375"/>
    </inertial>
    <visual><origin xyz="0 0 -0.11" rpy="0 0 0"/><geometry><cylinder radius="0.03" length="0.22"/></geometry></visual>
    <collision><origin xyz="0 0 -0.11" rpy="0 0 0"/><geometry><cylinder radius="0.03" length="0.22"/></geometry></collision>
  </link>
  <link name="imu">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="right_sole">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="left_sole">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="torso_fixed" type="fixed">
    <parent link="pelvis"/>
    <child link="torso"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <joint name="right_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="right_hip_yaw_link"/>
    <origin xyz="0 -0.08 -0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7" upper="0.5" effort="25.3" velocity="3.54"/>
  </joint>
  <joint name="right_hip_roll" type="revolute">
    <parent link="right_hip_yaw_link"/>
    <child link="right_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.35" effort="25.3" velocity="3.54"/>
  </joint>
  <joint name="right_hip_pitch" type="revolute">
    <parent link="right_hip_roll_link"/>
    <child link="right_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="0.6" effort="44.7" velocity="3.54"/>
  </joint>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.4" effort="44.7" velocity="3.54"/>
  </joint>
  <joint name="right_ankle_pitch" type="revolute">
    <parent link="right_shank"/>
    <child link="right_ankle_pitch_link"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.8" effort="44.7" velocity="3.54"/>
  </joint>
  <joint name="right_ankle_roll" type="revolute">
    <parent link="right_ankle_pitch_link"/>
    <child link="right_ankle_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="25.3" velocity="3.54"/>
  </joint>
  <joint name="right_ankle_ft" type="fixed">
    <parent link="right_ankle_roll_link"/>
    <child link="right_foot"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
  <joint name="left_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="left_hip_yaw_link"/>
    <origin xyz="0 0.08 -0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.7" effort="25.3" velocity="3.54"/>
  </joint>
  <joint name="left_hip_roll" type="revolute">
    <parent link="left_hip_yaw_link"/>
    <child link="left_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.35" upper="0.6" effort="25.3" velocity="3.54"/>
  </joint>
  <joint name="left_hip_pitch" type="revolute">
    <parent link="left_hip_roll_link"/>
    <child link="left_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="0.6" effort="44.7" velocity="3.54"/>
  </joint>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.4" effort="44.7" velocity="3.54"/>
  </joint>
  <joint name="left_ankle_pitch" type="revolute">
    <parent link="left_shank"/>
    <child link="left_ankle_pitch_link"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.8" effort="44.7" velocity="3.54"/>
  </joint>
  <joint name="left_ankle_roll" type="revolute">
    <parent link="left_ankle_pitch_link"/>
    <child link="left_ankle_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="25.3" velocity="3.54"/>
  </joint>
  <joint name="left_ankle_ft" type="fixed">
    <parent link="left_ankle_roll_link"/>
    <child link="left_foot"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
  <joint name="right_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="right_shoulder_pitch_link"/>
    <origin xyz="0 -0.19 0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="1" effort="5.1" velocity="3.55"/>
  </joint>
  <joint name="right_shoulder_roll" type="revolute">
    <parent link="right_shoulder_pitch_link"/>
    <child link="right_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="0.2" effort="5.1" velocity="3.55"/>
  </joint>
  <joint name="right_shoulder_yaw" type="revolute">
    <parent link="right_shoulder_roll_link"/>
    <child link="right_upper_arm"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="1.7" velocity="3.26"/>
  </joint>
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper_arm"/>
    <child link="right_forearm"/>
    <origin xyz="0 0 -0.18" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3" upper="0" effort="1.7" velocity="3.26"/>
  </joint>
  <joint name="left_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="left_shoulder_pitch_link"/>
    <origin xyz="0 0.19 0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="1" effort="5.1" velocity="3.55"/>
  </joint>
  <joint name="left_shoulder_roll" type="revolute">
    <parent link="left_shoulder_pitch_link"/>
    <child link="left_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="1.6" effort="5.1" velocity="3.55"/>
  </joint>
  <joint name="left_shoulder_yaw" type="revolute">
    <parent link="left_shoulder_roll_link"/>
    <child link="left_upper_arm"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="1.7" velocity="3.26"/>
  </joint>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper_arm"/>
    <child link="left_forearm"/>
    <origin xyz="0 0 -0.18" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3" upper="0" effort="1.7" velocity="3.26"/>
  </joint>
  <joint name="imu_frame_joint" type="fixed">
    <parent link="pelvis"/>
    <child link="imu"/>
    <origin xyz="-0.03 0 0.04" rpy="0 0 0"/>
  </joint>
  <joint name="right_sole_frame_joint" type="fixed">
    <parent link="right_foot"/>
    <child link="right_sole"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
  </joint>
  <joint name="left_sole_frame_joint" type="fixed">
    <parent link="left_foot"/>
    <child link="left_sole"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
  </joint>
</robot>
