<!--
  Allegro Hand v4 (right) on a 6-DoF actuated wrist: the project's own model, written from the
  published dimensions (shared design notes, allegro.md; the same numbers as MuJoCo Menagerie's
  wonik_allegro/right_hand.xml) with primitive collision geometry only.

  Hand configuration q (22) = the model's joint vector, in this order:
    wrist_x, wrist_y, wrist_z          slides along world x, y, z (m): palm frame origin
    wrist_yaw, wrist_pitch, wrist_roll hinges about z, then the yawed y, then the resulting x (rad)
    ffj0..ffj3, mfj0..mfj3, rfj0..rfj3, thj0..thj3  finger joints (rad)
  At q = 0 the palm faces down (grasping side towards world -z) and the fingers point along world
  +x, thumb on the +y side: a top-down grasp is near roll = 0 and a side grasp near roll = +-pi/2,
  both far from the pitch = +-pi/2 singularity of this z-y-x order.

  Contact parameters are the ones measured in the design notes (section 9): stiff contacts
  everywhere, compliant pads (3-7 mm penetration under a squeeze) on the fingertip geoms only.
-->
<mujoco model="allegro_right_wrist">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="allegro">
      <joint damping="0.3" armature="0.001" frictionloss="0"/>
      <position kp="10" forcerange="-0.7 0.7"/>
      <geom type="box" density="800" condim="4" friction="1 0.01 0.0001" solref="0.005 1"
            solimp="0.95 0.99 0.001 0.5 2" margin="0" rgba="0.2 0.2 0.2 1" group="3"/>
      <site type="sphere" size="0.002" rgba="1 0.2 0.2 1" group="4"/>
      <default class="pad">
        <geom type="capsule" solref="-300 -400" solimp="0.9 0.95 0.001 0.5 2" priority="1"
              rgba="0.9 0.9 0.9 1"/>
      </default>
      <default class="wrist_slide">
        <joint type="slide" damping="250" armature="0" limited="true"/>
        <position kp="20000" forcerange="-2000 2000"/>
      </default>
      <default class="wrist_hinge">
        <joint type="hinge" damping="6" armature="0.001" limited="true"/>
        <position kp="500" forcerange="-200 200"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="wrist_mount" childclass="allegro">
      <body name="wrist_x_link" gravcomp="1">
        <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
        <joint name="wrist_x" class="wrist_slide" axis="1 0 0" range="-0.6 0.6"/>
        <body name="wrist_y_link" gravcomp="1">
          <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
          <joint name="wrist_y" class="wrist_slide" axis="0 1 0" range="-0.6 0.6"/>
          <body name="wrist_z_link" gravcomp="1">
            <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
            <joint name="wrist_z" class="wrist_slide" axis="0 0 1" range="-0.1 0.8"/>
            <body name="wrist_yaw_link" gravcomp="1">
              <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
              <joint name="wrist_yaw" class="wrist_hinge" axis="0 0 1" range="-3.14159 3.14159"/>
              <body name="wrist_pitch_link" gravcomp="1">
                <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
                <joint name="wrist_pitch" class="wrist_hinge" axis="0 1 0" range="-1.5 1.5"/>
                <body name="wrist_roll_link" gravcomp="1">
                  <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
                  <joint name="wrist_roll" class="wrist_hinge" axis="1 0 0" range="-3.14159 3.14159"/>
                  <!-- Ry(+90 deg): palm +z (fingers) -> world +x, palm +x (grasping side) -> world -z -->
                  <body name="palm" quat="0.70710678 0 0.70710678 0" gravcomp="1">
                    <geom name="palm" size="0.0204 0.0565 0.0475" pos="-0.0093 0 -0.0475"/>
                    <site name="palm_center" pos="0.0111 0 -0.0475"/>
                    <!-- index (first finger) -->
                    <body name="ff_base" pos="0 0.0435 -0.001542" quat="0.999048 -0.0436194 0 0" gravcomp="1">
                      <joint name="ffj0" axis="0 0 1" range="-0.47 0.47"/>
                      <geom name="ff_base" size="0.0098 0.01375 0.0082" pos="0 0 0.0082"/>
                      <body name="ff_proximal" pos="0 0 0.0164" gravcomp="1">
                        <joint name="ffj1" axis="0 1 0" range="-0.196 1.61"/>
                        <geom name="ff_proximal" size="0.0098 0.01375 0.027" pos="0 0 0.027"/>
                        <body name="ff_medial" pos="0 0 0.054" gravcomp="1">
                          <joint name="ffj2" axis="0 1 0" range="-0.174 1.709"/>
                          <geom name="ff_medial" size="0.0098 0.01375 0.0192" pos="0 0 0.0192"/>
                          <body name="ff_distal" pos="0 0 0.0384" gravcomp="1">
                            <joint name="ffj3" axis="0 1 0" range="-0.227 1.618"/>
                            <geom name="ff_distal" size="0.0098 0.01375 0.008" pos="0 0 0.008"/>
                            <body name="ff_tip" gravcomp="1">
                              <geom name="ff_tip" class="pad" size="0.012 0.01" pos="0 0 0.019"/>
                              <site name="ff_pad" pos="0.0084853 0 0.0374853"/>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                    <!-- middle -->
                    <body name="mf_base" pos="0 0 0.0007" gravcomp="1">
                      <joint name="mfj0" axis="0 0 1" range="-0.47 0.47"/>
                      <geom name="mf_base" size="0.0098 0.01375 0.0082" pos="0 0 0.0082"/>
                      <body name="mf_proximal" pos="0 0 0.0164" gravcomp="1">
                        <joint name="mfj1" axis="0 1 0" range="-0.196 1.61"/>
                        <geom name="mf_proximal" size="0.0098 0.01375 0.027" pos="0 0 0.027"/>
                        <body name="mf_medial" pos="0 0 0.054" gravcomp="1">
                          <joint name="mfj2" axis="0 1 0" range="-0.174 1.709"/>
                          <geom name="mf_medial" size="0.0098 0.01375 0.0192" pos="0 0 0.0192"/>
                          <body name="mf_distal" pos="0 0 0.0384" gravcomp="1">
                            <joint name="mfj3" axis="0 1 0" range="-0.227 1.618"/>
                            <geom name="mf_distal" size="0.0098 0.01375 0.008" pos="0 0 0.008"/>
                            <body name="mf_tip" gravcomp="1">
                              <geom name="mf_tip" class="pad" size="0.012 0.01" pos="0 0 0.019"/>
                              <site name="mf_pad" pos="0.0084853 0 0.0374853"/>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                    <!-- ring (unused by three-finger grasps; held clear) -->
                    <body name="rf_base" pos="0 -0.0435 -0.001542" quat="0.999048 0.0436194 0 0" gravcomp="1">
                      <joint name="rfj0" axis="0 0 1" range="-0.47 0.47"/>
                      <geom name="rf_base" size="0.0098 0.01375 0.0082" pos="0 0 0.0082"/>
                      <body name="rf_proximal" pos="0 0 0.0164" gravcomp="1">
                        <joint name="rfj1" axis="0 1 0" range="-0.196 1.61"/>
                        <geom name="rf_proximal" size="0.0098 0.01375 0.027" pos="0 0 0.027"/>
                        <body name="rf_medial" pos="0 0 0.054" gravcomp="1">
                          <joint name="rfj2" axis="0 1 0" range="-0.174 1.709"/>
                          <geom name="rf_medial" size="0.0098 0.01375 0.0192" pos="0 0 0.0192"/>
                          <body name="rf_distal" pos="0 0 0.0384" gravcomp="1">
                            <joint name="rfj3" axis="0 1 0" range="-0.227 1.618"/>
                            <geom name="rf_distal" size="0.0098 0.01375 0.008" pos="0 0 0.008"/>
                            <body name="rf_tip" gravcomp="1">
                              <geom name="rf_tip" class="pad" size="0.012 0.01" pos="0 0 0.019"/>
                              <site name="rf_pad" pos="0.0084853 0 0.0374853"/>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                    <!-- thumb -->
                    <body name="th_base" pos="-0.0182 0.019333 -0.045987" quat="0.477714 -0.521334 -0.521334 -0.477714" gravcomp="1">
                      <joint name="thj0" axis="-1 0 0" range="0.263 1.396"/>
                      <geom name="th_base" size="0.0179 0.017 0.02275" pos="-0.0179 0.009 0.0145"/>
                      <body name="th_proximal" pos="-0.027 0.005 0.0399" gravcomp="1">
                        <joint name="thj1" axis="0 0 1" range="-0.105 1.163"/>
                        <geom name="th_proximal" size="0.0098 0.01375 0.00885" pos="0 0 0.00885"/>
                        <body name="th_medial" pos="0 0 0.0177" gravcomp="1">
                          <joint name="thj2" axis="0 1 0" range="-0.189 1.644"/>
                          <geom name="th_medial" size="0.0098 0.01375 0.0257" pos="0 0 0.0257"/>
                          <body name="th_distal" pos="0 0 0.0514" gravcomp="1">
                            <joint name="thj3" axis="0 1 0" range="-0.162 1.719"/>
                            <geom name="th_distal" size="0.0098 0.01375 0.0157" pos="0 0 0.0157"/>
                            <body name="th_tip" gravcomp="1">
                              <geom name="th_tip" class="pad" size="0.012 0.008" pos="0 0 0.035"/>
                              <site name="th_pad" pos="0.0084853 0 0.0514853"/>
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
    <exclude body1="palm" body2="ff_base"/>
    <exclude body1="palm" body2="mf_base"/>
    <exclude body1="palm" body2="rf_base"/>
    <exclude body1="palm" body2="th_base"/>
    <exclude body1="palm" body2="th_proximal"/>
  </contact>

  <actuator>
    <position name="wrist_x" joint="wrist_x" class="wrist_slide" ctrlrange="-0.6 0.6"/>
    <position name="wrist_y" joint="wrist_y" class="wrist_slide" ctrlrange="-0.6 0.6"/>
    <position name="wrist_z" joint="wrist_z" class="wrist_slide" ctrlrange="-0.1 0.8"/>
    <position name="wrist_yaw" joint="wrist_yaw" class="wrist_hinge" ctrlrange="-3.14159 3.14159"/>
    <position name="wrist_pitch" joint="wrist_pitch" class="wrist_hinge" ctrlrange="-1.5 1.5"/>
    <position name="wrist_roll" joint="wrist_roll" class="wrist_hinge" ctrlrange="-3.14159 3.14159"/>
    <position name="ffj0" joint="ffj0" class="allegro" ctrlrange="-0.47 0.47"/>
    <position name="ffj1" joint="ffj1" class="allegro" ctrlrange="-0.196 1.61"/>
    <position name="ffj2" joint="ffj2" class="allegro" ctrlrange="-0.174 1.709"/>
    <position name="ffj3" joint="ffj3" class="allegro" ctrlrange="-0.227 1.618"/>
    <position name="mfj0" joint="mfj0" class="allegro" ctrlrange="-0.47 0.47"/>
    <position name="mfj1" joint="mfj1" class="allegro" ctrlrange="-0.196 1.61"/>
    <position name="mfj2" joint="mfj2" class="allegro" ctrlrange="-0.174 1.709"/>
    <position name="mfj3" joint="mfj3" class="allegro" ctrlrange="-0.227 1.618"/>
    <position name="rfj0" joint="rfj0" class="allegro" ctrlrange="-0.47 0.47"/>
    <position name="rfj1" joint="rfj1" class="allegro" ctrlrange="-0.196 1.61"/>
    <position name="rfj2" joint="rfj2" class="allegro" ctrlrange="-0.174 1.709"/>
    <position name="rfj3" joint="rfj3" class="allegro" ctrlrange="-0.227 1.618"/>
    <position name="thj0" joint="thj0" class="allegro" ctrlrange="0.263 1.396"/>
    <position name="thj1" joint="thj1" class="allegro" ctrlrange="-0.105 1.163"/>
    <position name="thj2" joint="thj2" class="allegro" ctrlrange="-0.189 1.644"/>
    <position name="thj3" joint="thj3" class="allegro" ctrlrange="-0.162 1.719"/>
  </actuator>
</mujoco>
