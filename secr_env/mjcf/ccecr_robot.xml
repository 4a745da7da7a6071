<!-- secr-env preset 'ccecr' (robot), generated with mujoco 4.1.0 by `secr-env mjcf`; do not edit -->
<mujoco model="ccecr_robot">
  <compiler angle="radian"/>

  <option impratio="10" integrator="implicitfast" cone="elliptic" jacobian="dense"/>

  <size nkey="1"/>

  <worldbody>
    <body name="robot_base">
      <site name="base" size="0.002" rgba="0.2 0.2 0.2 0.5"/>
      <body name="disk_00" pos="0 0 0.01">
        <inertial pos="0 0 0" mass="0.00905486" diaginertia="9.38498e-07 9.38498e-07 1.27334e-06"/>
        <geom name="disk_00_shell" size="0.015 0.008" type="cylinder" condim="6" friction="0.8 0.003 0.015" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
        <site name="disk_00_center" size="0.001" group="3" rgba="0.1 0.1 0.1 1"/>
        <site name="bend_hole_00" size="0.0005" pos="0.012 0 0" group="4"/>
        <site name="contract_a_hole_00" size="0.0005" pos="0 0.012 0" group="4"/>
        <site name="contract_b_hole_00" size="0.0005" pos="0 -0.012 0" group="4"/>
        <body name="roll_00">
          <inertial pos="0 0 0" mass="9.05486e-06" diaginertia="9.38498e-10 9.38498e-10 1.27334e-09"/>
          <joint name="roll_00_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
          <joint name="roll_00_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
          <joint name="contract_00" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="21704.6" range="-0.002 0" armature="0.001" damping="4340.93" limited="true"/>
          <body name="disk_01" pos="0 0 0.02">
            <inertial pos="0 0 0" mass="0.00905486" diaginertia="9.38498e-07 9.38498e-07 1.27334e-06"/>
            <joint name="roll_00_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
            <joint name="roll_00_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
            <geom name="disk_01_shell" size="0.015 0.008" type="cylinder" condim="6" friction="0.8 0.003 0.015" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
            <site name="disk_01_center" size="0.001" group="3" rgba="0.1 0.1 0.1 1"/>
            <site name="bend_hole_01" size="0.0005" pos="0.012 0 0" group="4"/>
            <site name="contract_a_hole_01" size="0.0005" pos="0 0.012 0" group="4"/>
            <site name="contract_b_hole_01" size="0.0005" pos="0 -0.012 0" group="4"/>
            <body name="roll_01">
              <inertial pos="0 0 0" mass="9.05486e-06" diaginertia="9.38498e-10 9.38498e-10 1.27334e-09"/>
              <joint name="roll_01_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
              <joint name="roll_01_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
              <joint name="contract_01" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="21704.6" range="-0.002 0" armature="0.001" damping="4340.93" limited="true"/>
              <body name="disk_02" pos="0 0 0.02">
                <inertial pos="0 0 0" mass="0.00905486" diaginertia="9.38498e-07 9.38498e-07 1.27334e-06"/>
                <joint name="roll_01_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                <joint name="roll_01_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                <geom name="disk_02_shell" size="0.015 0.008" type="cylinder" condim="6" friction="0.8 0.003 0.015" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                <site name="disk_02_center" size="0.001" group="3" rgba="0.1 0.1 0.1 1"/>
                <site name="bend_hole_02" size="0.0005" pos="0.012 0 0" group="4"/>
                <site name="contract_a_hole_02" size="0.0005" pos="0 0.012 0" group="4"/>
                <site name="contract_b_hole_02" size="0.0005" pos="0 -0.012 0" group="4"/>
                <body name="roll_02">
                  <inertial pos="0 0 0" mass="9.05486e-06" diaginertia="9.38498e-10 9.38498e-10 1.27334e-09"/>
                  <joint name="roll_02_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                  <joint name="roll_02_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                  <joint name="contract_02" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="21704.6" range="-0.002 0" armature="0.001" damping="4340.93" limited="true"/>
                  <body name="disk_03" pos="0 0 0.02">
                    <inertial pos="0 0 0" mass="0.00905486" diaginertia="9.38498e-07 9.38498e-07 1.27334e-06"/>
                    <joint name="roll_02_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                    <joint name="roll_02_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                    <geom name="disk_03_shell" size="0.015 0.008" type="cylinder" condim="6" friction="0.8 0.003 0.015" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                    <site name="disk_03_center" size="0.001" group="3" rgba="0.1 0.1 0.1 1"/>
                    <site name="bend_hole_03" size="0.0005" pos="0.012 0 0" group="4"/>
                    <site name="contract_a_hole_03" size="0.0005" pos="0 0.012 0" group="4"/>
                    <site name="contract_b_hole_03" size="0.0005" pos="0 -0.012 0" group="4"/>
                    <body name="roll_03">
                      <inertial pos="0 0 0" mass="9.05486e-06" diaginertia="9.38498e-10 9.38498e-10 1.27334e-09"/>
                      <joint name="roll_03_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                      <joint name="roll_03_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                      <joint name="contract_03" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="21704.6" range="-0.002 0" armature="0.001" damping="4340.93" limited="true"/>
                      <body name="disk_04" pos="0 0 0.02">
                        <inertial pos="0 0 0" mass="0.00905486" diaginertia="9.38498e-07 9.38498e-07 1.27334e-06"/>
                        <joint name="roll_03_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                        <joint name="roll_03_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                        <geom name="disk_04_shell" size="0.015 0.008" type="cylinder" condim="6" friction="0.8 0.003 0.015" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                        <site name="disk_04_center" size="0.001" group="3" rgba="0.1 0.1 0.1 1"/>
                        <site name="bend_hole_04" size="0.0005" pos="0.012 0 0" group="4"/>
                        <site name="contract_a_hole_04" size="0.0005" pos="0 0.012 0" group="4"/>
                        <site name="contract_b_hole_04" size="0.0005" pos="0 -0.012 0" group="4"/>
                        <body name="roll_04">
                          <inertial pos="0 0 0" mass="9.05486e-06" diaginertia="9.38498e-10 9.38498e-10 1.27334e-09"/>
                          <joint name="roll_04_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                          <joint name="roll_04_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                          <joint name="contract_04" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="21704.6" range="-0.002 0" armature="0.001" damping="4340.93" limited="true"/>
                          <body name="disk_05" pos="0 0 0.02">
                            <inertial pos="0 0 0" mass="0.00905486" diaginertia="9.38498e-07 9.38498e-07 1.27334e-06"/>
                            <joint name="roll_04_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                            <joint name="roll_04_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                            <geom name="disk_05_shell" size="0.015 0.008" type="cylinder" condim="6" friction="0.8 0.003 0.015" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                            <site name="disk_05_center" size="0.001" group="3" rgba="0.1 0.1 0.1 1"/>
                            <site name="bend_hole_05" size="0.0005" pos="0.012 0 0" group="4"/>
                            <body name="roll_05">
                              <inertial pos="0 0 0" mass="9.05486e-06" diaginertia="9.38498e-10 9.38498e-10 1.27334e-09"/>
                              <joint name="roll_05_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                              <joint name="roll_05_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                              <joint name="contract_05" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="21704.6" range="-0.002 0" armature="0.001" damping="4340.93" limited="true"/>
                              <body name="disk_06" pos="0 0 0.02">
                                <inertial pos="0 0 0" mass="0.00905486" diaginertia="9.38498e-07 9.38498e-07 1.27334e-06"/>
                                <joint name="roll_05_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                                <joint name="roll_05_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                                <geom name="disk_06_shell" size="0.015 0.008" type="cylinder" condim="6" friction="0.8 0.003 0.015" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                                <site name="disk_06_center" size="0.001" group="3" rgba="0.1 0.1 0.1 1"/>
                                <site name="bend_hole_06" size="0.0005" pos="0.012 0 0" group="4"/>
                                <body name="roll_06">
                                  <inertial pos="0 0 0" mass="9.05486e-06" diaginertia="9.38498e-10 9.38498e-10 1.27334e-09"/>
                                  <joint name="roll_06_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                                  <joint name="roll_06_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                                  <joint name="contract_06" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="21704.6" range="-0.002 0" armature="0.001" damping="4340.93" limited="true"/>
                                  <body name="disk_07" pos="0 0 0.02">
                                    <inertial pos="0 0 0" mass="0.00905486" diaginertia="9.38498e-07 9.38498e-07 1.27334e-06"/>
                                    <joint name="roll_06_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                                    <joint name="roll_06_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                                    <geom name="disk_07_shell" size="0.015 0.008" type="cylinder" condim="6" friction="0.8 0.003 0.015" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                                    <site name="disk_07_center" size="0.001" group="3" rgba="0.1 0.1 0.1 1"/>
                                    <site name="bend_hole_07" size="0.0005" pos="0.012 0 0" group="4"/>
                                    <body name="roll_07">
                                      <inertial pos="0 0 0" mass="9.05486e-06" diaginertia="9.38498e-10 9.38498e-10 1.27334e-09"/>
                                      <joint name="roll_07_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                                      <joint name="roll_07_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                                      <joint name="contract_07" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="21704.6" range="-0.002 0" armature="0.001" damping="4340.93" limited="true"/>
                                      <body name="disk_08" pos="0 0 0.02">
                                        <inertial pos="0 0 0" mass="0.00905486" diaginertia="9.38498e-07 9.38498e-07 1.27334e-06"/>
                                        <joint name="roll_07_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                                        <joint name="roll_07_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                                        <geom name="disk_08_shell" size="0.015 0.008" type="cylinder" condim="6" friction="0.8 0.003 0.015" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                                        <site name="disk_08_center" size="0.001" group="3" rgba="0.1 0.1 0.1 1"/>
                                        <site name="bend_hole_08" size="0.0005" pos="0.012 0 0" group="4"/>
                                        <body name="roll_08">
                                          <inertial pos="0 0 0" mass="9.05486e-06" diaginertia="9.38498e-10 9.38498e-10 1.27334e-09"/>
                                          <joint name="roll_08_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                                          <joint name="roll_08_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                                          <joint name="contract_08" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="21704.6" range="-0.002 0" armature="0.001" damping="4340.93" limited="true"/>
                                          <body name="disk_09" pos="0 0 0.02">
                                            <inertial pos="0 0 0" mass="0.00905486" diaginertia="9.38498e-07 9.38498e-07 1.27334e-06"/>
                                            <joint name="roll_08_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="0 1 0" limited="true"/>
                                            <joint name="roll_08_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.019697" range="-0.218166 0.218166" armature="1e-05" damping="0.00393939" axis="1 0 0" limited="true"/>
                                            <geom name="disk_09_shell" size="0.015 0.008" type="cylinder" condim="6" friction="0.8 0.003 0.015" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                                            <site name="disk_09_center" size="0.001" group="3" rgba="0.1 0.1 0.1 1"/>
                                            <site name="bend_hole_09" size="0.0005" pos="0.012 0 0" group="4"/>
                                            <site name="tip" size="0.003" pos="0 0 0.01" rgba="0.1 0.8 0.1 1"/>
                                          </body>
                                        </body>
                                      </body>
                                    </body>
                                  </body>
                                </body>
                              </body>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="disk_00" body2="disk_01"/>
    <exclude body1="disk_01" body2="disk_02"/>
    <exclude body1="disk_02" body2="disk_03"/>
    <exclude body1="disk_03" body2="disk_04"/>
    <exclude body1="disk_04" body2="disk_05"/>
    <exclude body1="disk_05" body2="disk_06"/>
    <exclude body1="disk_06" body2="disk_07"/>
    <exclude body1="disk_07" body2="disk_08"/>
    <exclude body1="disk_08" body2="disk_09"/>
  </contact>

  <tendon>
    <spatial name="bend" actuatorfrclimited="true" actuatorfrcrange="0 3.43233" width="0.001" rgba="0.85 0.1 0.1 1" springlength="0.18">
      <site site="bend_hole_00"/>
      <site site="bend_hole_01"/>
      <site site="bend_hole_02"/>
      <site site="bend_hole_03"/>
      <site site="bend_hole_04"/>
      <site site="bend_hole_05"/>
      <site site="bend_hole_06"/>
      <site site="bend_hole_07"/>
      <site site="bend_hole_08"/>
      <site site="bend_hole_09"/>
    </spatial>
    <spatial name="contract_a" actuatorfrclimited="true" actuatorfrcrange="0 3.43233" width="0.001" rgba="0.1 0.3 0.9 1" springlength="0.08">
      <site site="contract_a_hole_00"/>
      <site site="contract_a_hole_01"/>
      <site site="contract_a_hole_02"/>
      <site site="contract_a_hole_03"/>
      <site site="contract_a_hole_04"/>
    </spatial>
    <spatial name="contract_b" actuatorfrclimited="true" actuatorfrcrange="0 3.43233" width="0.001" rgba="0.1 0.6 0.9 1" springlength="0.08">
      <site site="contract_b_hole_00"/>
      <site site="contract_b_hole_01"/>
      <site site="contract_b_hole_02"/>
      <site site="contract_b_hole_03"/>
      <site site="contract_b_hole_04"/>
    </spatial>
  </tendon>

  <equality>
    <joint name="rolling_00_y" joint1="roll_00_y_b" joint2="roll_00_y_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_00_x" joint1="roll_00_x_b" joint2="roll_00_x_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_01_y" joint1="roll_01_y_b" joint2="roll_01_y_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_01_x" joint1="roll_01_x_b" joint2="roll_01_x_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_02_y" joint1="roll_02_y_b" joint2="roll_02_y_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_02_x" joint1="roll_02_x_b" joint2="roll_02_x_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_03_y" joint1="roll_03_y_b" joint2="roll_03_y_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_03_x" joint1="roll_03_x_b" joint2="roll_03_x_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_04_y" joint1="roll_04_y_b" joint2="roll_04_y_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_04_x" joint1="roll_04_x_b" joint2="roll_04_x_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_05_y" joint1="roll_05_y_b" joint2="roll_05_y_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_05_x" joint1="roll_05_x_b" joint2="roll_05_x_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_06_y" joint1="roll_06_y_b" joint2="roll_06_y_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_06_x" joint1="roll_06_x_b" joint2="roll_06_x_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_07_y" joint1="roll_07_y_b" joint2="roll_07_y_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_07_x" joint1="roll_07_x_b" joint2="roll_07_x_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_08_y" joint1="roll_08_y_b" joint2="roll_08_y_a" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_08_x" joint1="roll_08_x_b" joint2="roll_08_x_a" solref="0.004" solimp="0.9999 0.9999"/>
  </equality>

  <actuator>
    <general name="servo_bend" tendon="bend" ctrlrange="0 2.45537" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.07" biastype="affine" gainprm="14" biasprm="-72 -8 -0.04"/>
    <general name="servo_contract_a" tendon="contract_a" ctrlrange="0 0.499688" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.07" biastype="affine" gainprm="14" biasprm="-32 -8 -0.04"/>
    <general name="servo_contract_b" tendon="contract_b" ctrlrange="0 0.499688" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.07" biastype="affine" gainprm="14" biasprm="-32 -8 -0.04"/>
    <general name="servo_bend_pole2" tendon="bend" ctrlrange="0 2.45537" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.03" gainprm="-6"/>
    <general name="servo_contract_a_pole2" tendon="contract_a" ctrlrange="0 0.499688" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.03" gainprm="-6"/>
    <general name="servo_contract_b_pole2" tendon="contract_b" ctrlrange="0 0.499688" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.03" gainprm="-6"/>
  </actuator>

  <sensor>

    <tendonpos tendon="bend" name="bend_length"/>

    <tendonactuatorfrc tendon="bend" name="bend_servo_torque"/>

    <tendonpos tendon="contract_a" name="contract_a_length"/>

    <tendonactuatorfrc tendon="contract_a" name="contract_a_servo_torque"/>

    <tendonpos tendon="contract_b" name="contract_b_length"/>

    <tendonactuatorfrc tendon="contract_b" name="contract_b_servo_torque"/>
    <framepos objtype="site" objname="tip" name="tip_pos_world"/>
    <framequat objtype="site" objname="tip" name="tip_quat_world"/>
  </sensor>

  <keyframe>
    <key name="home"/>
  </keyframe>
</mujoco>
