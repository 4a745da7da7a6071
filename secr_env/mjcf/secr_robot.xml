<!-- secr-env preset 'secr' (robot), generated with mujoco 4.1.0 by `secr-env mjcf`; do not edit -->
<mujoco model="secr_robot">
  <compiler angle="radian"/>

  <option impratio="10" integrator="implicitfast" cone="elliptic" jacobian="dense"/>

  <size nkey="1"/>

  <worldbody>
    <body name="robot_base">
      <site name="base" size="0.002" rgba="0.2 0.2 0.2 0.5"/>
      <body name="disk_00" pos="0 0 0.0215">
        <inertial pos="0 0 0" mass="0.0493476" diaginertia="1.42687e-05 1.42687e-05 1.333e-05"/>
        <geom name="disk_00_shell" size="0.022 0.0172" type="cylinder" condim="6" friction="0.8 0.0044 0.022" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
        <site name="disk_00_center" size="0.00215" group="3" rgba="0.1 0.1 0.1 1"/>
        <site name="bend_hole_00" size="0.0005" pos="0.0176 0 0" group="4"/>
        <site name="contract_a_hole_00" size="0.0005" pos="0 0.0176 0" group="4"/>
        <site name="contract_b_hole_00" size="0.0005" pos="0 -0.0176 0" group="4"/>
        <body name="roll_00">
          <inertial pos="0 0 0" mass="3.24956e-05" diaginertia="7.1118e-09 7.1118e-09 6.64396e-09"/>
          <joint name="roll_00_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.124576" range="-0.365399 0.365399" armature="1e-05" damping="0.0249151" axis="1 0 0" limited="true"/>
          <joint name="roll_00_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.124576" range="-0.365399 0.365399" armature="1e-05" damping="0.0249151" axis="0 1 0" limited="true"/>
          <joint name="contract_00" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="36507.2" range="-0.0040205 0" armature="0.00162478" damping="7301.44" limited="true"/>
          <body name="disk_01" pos="0 0 0.040205">
            <inertial pos="0 0 0" mass="0.0324956" diaginertia="7.1118e-06 7.1118e-06 6.64396e-06"/>
            <joint name="roll_00_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.108381" range="-0.419999 0.419999" armature="1e-05" damping="0.0216762" axis="0 1 0" limited="true"/>
            <joint name="roll_00_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.108381" range="-0.419999 0.419999" armature="1e-05" damping="0.0216762" axis="1 0 0" limited="true"/>
            <geom name="disk_01_shell" size="0.01914 0.014964" type="cylinder" condim="6" friction="0.8 0.003828 0.01914" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
            <site name="disk_01_center" size="0.0018705" group="3" rgba="0.1 0.1 0.1 1"/>
            <site name="bend_hole_01" size="0.0005" pos="0.015312 0 0" group="4"/>
            <site name="contract_a_hole_01" size="0.0005" pos="0 0.015312 0" group="4"/>
            <site name="contract_b_hole_01" size="0.0005" pos="0 -0.015312 0" group="4"/>
            <body name="roll_01">
              <inertial pos="0 0 0" mass="2.13984e-05" diaginertia="3.54467e-09 3.54467e-09 3.31149e-09"/>
              <joint name="roll_01_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0820334" range="-0.365399 0.365399" armature="1e-05" damping="0.0164067" axis="1 0 0" limited="true"/>
              <joint name="roll_01_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0820334" range="-0.365399 0.365399" armature="1e-05" damping="0.0164067" axis="0 1 0" limited="true"/>
              <joint name="contract_01" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="31761.3" range="-0.00349783 0" armature="0.00106992" damping="6352.26" limited="true"/>
              <body name="disk_02" pos="0 0 0.0349783">
                <inertial pos="0 0 0" mass="0.0213984" diaginertia="3.54467e-06 3.54467e-06 3.31149e-06"/>
                <joint name="roll_01_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0713691" range="-0.419999 0.419999" armature="1e-05" damping="0.0142738" axis="0 1 0" limited="true"/>
                <joint name="roll_01_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0713691" range="-0.419999 0.419999" armature="1e-05" damping="0.0142738" axis="1 0 0" limited="true"/>
                <geom name="disk_02_shell" size="0.0166518 0.0130187" type="cylinder" condim="6" friction="0.8 0.00333036 0.0166518" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                <site name="disk_02_center" size="0.00162733" group="3" rgba="0.1 0.1 0.1 1"/>
                <site name="bend_hole_02" size="0.0005" pos="0.0133214 0 0" group="4"/>
                <site name="contract_a_hole_02" size="0.0005" pos="0 0.0133214 0" group="4"/>
                <site name="contract_b_hole_02" size="0.0005" pos="0 -0.0133214 0" group="4"/>
                <body name="roll_02">
                  <inertial pos="0 0 0" mass="1.40909e-05" diaginertia="1.76674e-09 1.76674e-09 1.65052e-09"/>
                  <joint name="roll_02_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0540193" range="-0.365399 0.365399" armature="1e-05" damping="0.0108039" axis="1 0 0" limited="true"/>
                  <joint name="roll_02_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0540193" range="-0.365399 0.365399" armature="1e-05" damping="0.0108039" axis="0 1 0" limited="true"/>
                  <joint name="contract_02" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="27632.3" range="-0.00304312 0" armature="0.001" damping="5526.46" limited="true"/>
                  <body name="disk_03" pos="0 0 0.0304312">
                    <inertial pos="0 0 0" mass="0.0140909" diaginertia="1.76674e-06 1.76674e-06 1.65052e-06"/>
                    <joint name="roll_02_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0469968" range="-0.419999 0.419999" armature="1e-05" damping="0.00939935" axis="0 1 0" limited="true"/>
                    <joint name="roll_02_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0469968" range="-0.419999 0.419999" armature="1e-05" damping="0.00939935" axis="1 0 0" limited="true"/>
                    <geom name="disk_03_shell" size="0.0144871 0.0113263" type="cylinder" condim="6" friction="0.8 0.00289741 0.0144871" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                    <site name="disk_03_center" size="0.00141578" group="3" rgba="0.1 0.1 0.1 1"/>
                    <site name="bend_hole_03" size="0.0005" pos="0.0115897 0 0" group="4"/>
                    <site name="contract_a_hole_03" size="0.0005" pos="0 0.0115897 0" group="4"/>
                    <site name="contract_b_hole_03" size="0.0005" pos="0 -0.0115897 0" group="4"/>
                    <body name="roll_03">
                      <inertial pos="0 0 0" mass="9.27892e-06" diaginertia="8.80579e-10 8.80579e-10 8.22652e-10"/>
                      <joint name="roll_03_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0355719" range="-0.365399 0.365399" armature="1e-05" damping="0.00711437" axis="1 0 0" limited="true"/>
                      <joint name="roll_03_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0355719" range="-0.365399 0.365399" armature="1e-05" damping="0.00711437" axis="0 1 0" limited="true"/>
                      <joint name="contract_03" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="24040.1" range="-0.00264751 0" armature="0.001" damping="4808.02" limited="true"/>
                      <body name="disk_04" pos="0 0 0.0264751">
                        <inertial pos="0 0 0" mass="0.00927892" diaginertia="8.80579e-07 8.80579e-07 8.22652e-07"/>
                        <joint name="roll_03_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0309475" range="-0.419999 0.419999" armature="1e-05" damping="0.0061895" axis="0 1 0" limited="true"/>
                        <joint name="roll_03_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0309475" range="-0.419999 0.419999" armature="1e-05" damping="0.0061895" axis="1 0 0" limited="true"/>
                        <geom name="disk_04_shell" size="0.0126037 0.00985384" type="cylinder" condim="6" friction="0.8 0.00252075 0.0126037" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                        <site name="disk_04_center" size="0.00123173" group="3" rgba="0.1 0.1 0.1 1"/>
                        <site name="bend_hole_04" size="0.0005" pos="0.010083 0 0" group="4"/>
                        <body name="roll_04">
                          <inertial pos="0 0 0" mass="6.11019e-06" diaginertia="4.38899e-10 4.38899e-10 4.10027e-10"/>
                          <joint name="roll_04_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0234242" range="-0.365399 0.365399" armature="1e-05" damping="0.00468483" axis="1 0 0" limited="true"/>
                          <joint name="roll_04_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0234242" range="-0.365399 0.365399" armature="1e-05" damping="0.00468483" axis="0 1 0" limited="true"/>
                          <joint name="contract_04" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="20914.9" range="-0.00230333 0" armature="0.001" damping="4182.98" limited="true"/>
                          <body name="disk_05" pos="0 0 0.0230333">
                            <inertial pos="0 0 0" mass="0.00611019" diaginertia="4.38899e-07 4.38899e-07 4.10027e-07"/>
                            <joint name="roll_04_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.020379" range="-0.419999 0.419999" armature="1e-05" damping="0.00407581" axis="0 1 0" limited="true"/>
                            <joint name="roll_04_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.020379" range="-0.419999 0.419999" armature="1e-05" damping="0.00407581" axis="1 0 0" limited="true"/>
                            <geom name="disk_05_shell" size="0.0109653 0.00857284" type="cylinder" condim="6" friction="0.8 0.00219305 0.0109653" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                            <site name="disk_05_center" size="0.0010716" group="3" rgba="0.1 0.1 0.1 1"/>
                            <site name="bend_hole_05" size="0.0005" pos="0.00877221 0 0" group="4"/>
                            <body name="roll_05">
                              <inertial pos="0 0 0" mass="4.02358e-06" diaginertia="2.18756e-10 2.18756e-10 2.04366e-10"/>
                              <joint name="roll_05_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0154249" range="-0.365399 0.365399" armature="1e-05" damping="0.00308498" axis="1 0 0" limited="true"/>
                              <joint name="roll_05_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0154249" range="-0.365399 0.365399" armature="1e-05" damping="0.00308498" axis="0 1 0" limited="true"/>
                              <joint name="contract_05" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="18196" range="-0.0020039 0" armature="0.001" damping="3639.19" limited="true"/>
                              <body name="disk_06" pos="0 0 0.020039">
                                <inertial pos="0 0 0" mass="0.00402358" diaginertia="2.18756e-07 2.18756e-07 2.04366e-07"/>
                                <joint name="roll_05_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0134197" range="-0.419999 0.419999" armature="1e-05" damping="0.00268393" axis="0 1 0" limited="true"/>
                                <joint name="roll_05_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0134197" range="-0.419999 0.419999" armature="1e-05" damping="0.00268393" axis="1 0 0" limited="true"/>
                                <geom name="disk_06_shell" size="0.00953978 0.00745837" type="cylinder" condim="6" friction="0.8 0.00190796 0.00953978" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                                <site name="disk_06_center" size="0.000932296" group="3" rgba="0.1 0.1 0.1 1"/>
                                <site name="bend_hole_06" size="0.0005" pos="0.00763182 0 0" group="4"/>
                                <body name="roll_06">
                                  <inertial pos="0 0 0" mass="2.64954e-06" diaginertia="1.09033e-10 1.09033e-10 1.0186e-10"/>
                                  <joint name="roll_06_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0101573" range="-0.365399 0.365399" armature="1e-05" damping="0.00203147" axis="1 0 0" limited="true"/>
                                  <joint name="roll_06_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0101573" range="-0.365399 0.365399" armature="1e-05" damping="0.00203147" axis="0 1 0" limited="true"/>
                                  <joint name="contract_06" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="15830.5" range="-0.00174339 0" armature="0.001" damping="3166.1" limited="true"/>
                                  <body name="disk_07" pos="0 0 0.0174339">
                                    <inertial pos="0 0 0" mass="0.00264954" diaginertia="1.09033e-07 1.09033e-07 1.0186e-07"/>
                                    <joint name="roll_06_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.00883688" range="-0.419999 0.419999" armature="1e-05" damping="0.00176738" axis="0 1 0" limited="true"/>
                                    <joint name="roll_06_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.00883688" range="-0.419999 0.419999" armature="1e-05" damping="0.00176738" axis="1 0 0" limited="true"/>
                                    <geom name="disk_07_shell" size="0.00829961 0.00648878" type="cylinder" condim="6" friction="0.8 0.00165992 0.00829961" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                                    <site name="disk_07_center" size="0.000811098" group="3" rgba="0.1 0.1 0.1 1"/>
                                    <site name="bend_hole_07" size="0.0005" pos="0.00663968 0 0" group="4"/>
                                    <body name="roll_07">
                                      <inertial pos="0 0 0" mass="1.74473e-06" diaginertia="5.43442e-11 5.43442e-11 5.07693e-11"/>
                                      <joint name="roll_07_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.00668863" range="-0.365399 0.365399" armature="1e-05" damping="0.00133773" axis="1 0 0" limited="true"/>
                                      <joint name="roll_07_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.00668863" range="-0.365399 0.365399" armature="1e-05" damping="0.00133773" axis="0 1 0" limited="true"/>
                                      <joint name="contract_07" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="13772.5" range="-0.00151675 0" armature="0.001" damping="2754.5" limited="true"/>
                                      <body name="disk_08" pos="0 0 0.0151675">
                                        <inertial pos="0 0 0" mass="0.00174473" diaginertia="5.43442e-08 5.43442e-08 5.07693e-08"/>
                                        <joint name="roll_07_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.00581911" range="-0.419999 0.419999" armature="1e-05" damping="0.00116382" axis="0 1 0" limited="true"/>
                                        <joint name="roll_07_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.00581911" range="-0.419999 0.419999" armature="1e-05" damping="0.00116382" axis="1 0 0" limited="true"/>
                                        <geom name="disk_08_shell" size="0.00722066 0.00564524" type="cylinder" condim="6" friction="0.8 0.00144413 0.00722066" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                                        <site name="disk_08_center" size="0.000705655" group="3" rgba="0.1 0.1 0.1 1"/>
                                        <site name="bend_hole_08" size="0.0005" pos="0.00577653 0 0" group="4"/>
                                        <body name="roll_08">
                                          <inertial pos="0 0 0" mass="1.14891e-06" diaginertia="2.70863e-11 2.70863e-11 2.53045e-11"/>
                                          <joint name="roll_08_x_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.00440449" range="-0.365399 0.365399" armature="1e-05" damping="0.000880897" axis="1 0 0" limited="true"/>
                                          <joint name="roll_08_y_a" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.00440449" range="-0.365399 0.365399" armature="1e-05" damping="0.000880897" axis="0 1 0" limited="true"/>
                                          <joint name="contract_08" type="slide" solreflimit="0.004" solimplimit="0.99 0.999 0.0005" stiffness="11982.1" range="-0.00131958 0" armature="0.001" damping="2396.42" limited="true"/>
                                          <body name="disk_09" pos="0 0 0.0131958">
                                            <inertial pos="0 0 0" mass="0.00114891" diaginertia="2.70863e-08 2.70863e-08 2.53045e-08"/>
                                            <joint name="roll_08_y_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0038319" range="-0.419999 0.419999" armature="1e-05" damping="0.000766381" axis="0 1 0" limited="true"/>
                                            <joint name="roll_08_x_b" solreflimit="0.01" solimplimit="0.95 0.99" stiffness="0.0038319" range="-0.419999 0.419999" armature="1e-05" damping="0.000766381" axis="1 0 0" limited="true"/>
                                            <geom name="disk_09_shell" size="0.00628197 0.00491136" type="cylinder" condim="6" friction="0.8 0.00125639 0.00628197" solref="0.004" rgba="0.93 0.55 0.18 1" mass="0"/>
                                            <site name="disk_09_center" size="0.00061392" group="3" rgba="0.1 0.1 0.1 1"/>
                                            <site name="bend_hole_09" size="0.0005" pos="0.00502558 0 0" group="4"/>
                                            <site name="tip" size="0.003" pos="0 0 0.0061392" rgba="0.1 0.8 0.1 1"/>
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
    <spatial name="bend" actuatorfrclimited="true" actuatorfrcrange="0 3.43233" width="0.001" rgba="0.85 0.1 0.1 1" springlength="0.221317">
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
    <spatial name="contract_a" actuatorfrclimited="true" actuatorfrcrange="0 3.43233" width="0.001" rgba="0.1 0.3 0.9 1" springlength="0.105785">
      <site site="contract_a_hole_00"/>
      <site site="contract_a_hole_01"/>
      <site site="contract_a_hole_02"/>
      <site site="contract_a_hole_03"/>
    </spatial>
    <spatial name="contract_b" actuatorfrclimited="true" actuatorfrcrange="0 3.43233" width="0.001" rgba="0.1 0.6 0.9 1" springlength="0.105785">
      <site site="contract_b_hole_00"/>
      <site site="contract_b_hole_01"/>
      <site site="contract_b_hole_02"/>
      <site site="contract_b_hole_03"/>
    </spatial>
  </tendon>

  <equality>
    <joint name="rolling_00_y" joint1="roll_00_y_b" joint2="roll_00_y_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_00_x" joint1="roll_00_x_b" joint2="roll_00_x_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_01_y" joint1="roll_01_y_b" joint2="roll_01_y_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_01_x" joint1="roll_01_x_b" joint2="roll_01_x_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_02_y" joint1="roll_02_y_b" joint2="roll_02_y_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_02_x" joint1="roll_02_x_b" joint2="roll_02_x_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_03_y" joint1="roll_03_y_b" joint2="roll_03_y_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_03_x" joint1="roll_03_x_b" joint2="roll_03_x_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_04_y" joint1="roll_04_y_b" joint2="roll_04_y_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_04_x" joint1="roll_04_x_b" joint2="roll_04_x_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_05_y" joint1="roll_05_y_b" joint2="roll_05_y_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_05_x" joint1="roll_05_x_b" joint2="roll_05_x_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_06_y" joint1="roll_06_y_b" joint2="roll_06_y_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_06_x" joint1="roll_06_x_b" joint2="roll_06_x_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_07_y" joint1="roll_07_y_b" joint2="roll_07_y_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_07_x" joint1="roll_07_x_b" joint2="roll_07_x_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_08_y" joint1="roll_08_y_b" joint2="roll_08_y_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
    <joint name="rolling_08_x" joint1="roll_08_x_b" joint2="roll_08_x_a" polycoef="0 1.14943 0 0 0" solref="0.004" solimp="0.9999 0.9999"/>
  </equality>

  <actuator>
    <general name="servo_bend" tendon="bend" ctrlrange="0 3.61117" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.07" biastype="affine" gainprm="14" biasprm="-88.5267 -8 -0.04"/>
    <general name="servo_contract_a" tendon="contract_a" ctrlrange="0 0.782699" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.07" biastype="affine" gainprm="14" biasprm="-42.3142 -8 -0.04"/>
    <general name="servo_contract_b" tendon="contract_b" ctrlrange="0 0.782699" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.07" biastype="affine" gainprm="14" biasprm="-42.3142 -8 -0.04"/>
    <general name="servo_bend_pole2" tendon="bend" ctrlrange="0 3.61117" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.03" gainprm="-6"/>
    <general name="servo_contract_a_pole2" tendon="contract_a" ctrlrange="0 0.782699" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.03" gainprm="-6"/>
    <general name="servo_contract_b_pole2" tendon="contract_b" ctrlrange="0 0.782699" ctrllimited="true" gear="-50" dyntype="filterexact" dynprm="0.03" gainprm="-6"/>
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
