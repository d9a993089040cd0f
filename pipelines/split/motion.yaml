# grasp.yaml split in two processes over DDS: the motion side. It subscribes to the localised objects
# perception.yaml publishes, and picks them one by one into the bin exactly as grasp.yaml does (the
# sequencer, the IK and the arm's safety check run here, next to the arm: no motion command crosses
# the network). The robot's and the gripper's states go back on /cell/robot_state and
# /cell/gripper_state, and as sensor_msgs/JointState on /joint_states for ROS 2 tools. The run ends
# when the table is clear; it fails (exit 1) when an object is left or a device fails.
#
#   pipe-run pipelines/split/motion.yaml &
#   pipe-run pipelines/split/perception.yaml
pipekit: 1
name: split_motion

resources:
  # The same scene, placement and seed as motion.yaml: both processes start from the same table.
  world:
    type: sim_world
    params: {scene: ../../configs/scenes/paper.yaml, placement: random, classes: [1, 2, 4, 8, 20], count: [4], seed: 13}

nodes:
  # Perception frames from the other process, with their original stamps (the sequencer's clock).
  objects:
    type: dds_subscriber
    params: {topic: /cell/objects, message: pipekit_msgs/msg/LocalisedObjects, domain_id: 17, timeout_s: 120}

  sequencer:
    type: pick_sequencer
    inputs: {objects: objects.localised_objects, robot: robot.state, gripper: gripper.state, ik: ik.result}
    params:
      select: nearest
      pick_area_m: [0.45, 0.85, 0.15, 0.75]   # the scene's pick area; the bin lies outside it
      max_reach_m: 0.85
      dropoff_xyz_m: [0.30, -0.30, 0.35]      # over the bin
      home_xyz_m: [0.30, 0.20, 0.45]
      settle_frames: 3
      empty_frames: 15
      retries: 0
      fail_unless_clear: true
      # As grasp.yaml: each class's height and surface-to-axis distance (configs/objects/paper_objects.yaml).
      class_info:
        pepsi_can: {height_m: 0.1155, axis_offset_m: 0.0330}
        coffee_can: {height_m: 0.1275, axis_offset_m: 0.0265}
        energy_drink_can: {height_m: 0.1332, axis_offset_m: 0.0265}
        coke_can: {height_m: 0.1155, axis_offset_m: 0.0330}
        water_bottle: {height_m: 0.2185, axis_offset_m: 0.0320}
        green_tea_bottle: {height_m: 0.2277, axis_offset_m: 0.0330}
        cola_bottle: {height_m: 0.2275, axis_offset_m: 0.0325}
        yogurt_drink_bottle: {height_m: 0.1786, axis_offset_m: 0.0290}
        sports_drink_bottle: {height_m: 0.2205, axis_offset_m: 0.0340}
        juice_box: {height_m: 0.1465, axis_offset_m: 0.0200}
        milk_box: {height_m: 0.1375, axis_offset_m: 0.0225}
        tea_box: {height_m: 0.1800, axis_offset_m: 0.0250}
        waisted_cup: {height_m: 0.1622, axis_offset_m: 0.0220}
        soy_sauce_bottle: {height_m: 0.1962, axis_offset_m: 0.0300}
        juice_bottle: {height_m: 0.2321, axis_offset_m: 0.0400}
        ketchup_bottle: {height_m: 0.2093, axis_offset_m: 0.0300}
        milk_tea_bottle: {height_m: 0.1822, axis_offset_m: 0.0360}
        large_water_bottle: {height_m: 0.2355, axis_offset_m: 0.0380}
        biscuit_box: {height_m: 0.1156, axis_offset_m: 0.0275}
        noodle_cup: {height_m: 0.1214, axis_offset_m: 0.0371}

  ik:
    type: epson_ik
    inputs: {target: sequencer.tool_target, state: robot.state}

  robot:
    type: sim_robot
    inputs: {target: ik.joints}

  gripper:
    type: sim_gripper
    inputs: {command: sequencer.gripper_command}

  finished:
    type: null_sink
    inputs: {in: sequencer.done}
    params: {expect: 1}

  state_out:
    type: dds_publisher
    inputs: {robot_state: robot.state}
    params: {topic: /cell/robot_state, message: pipekit_msgs/msg/RobotState, domain_id: 17, durability: transient_local, history_depth: 1}

  gripper_out:
    type: dds_publisher
    inputs: {gripper_state: gripper.state}
    params: {topic: /cell/gripper_state, message: pipekit_msgs/msg/GripperState, domain_id: 17, durability: transient_local, history_depth: 1}

  joint_states:
    type: dds_publisher
    inputs: {robot_state: robot.state}
    params: {topic: /joint_states, message: sensor_msgs/msg/JointState, domain_id: 17, joint_names: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6]}
