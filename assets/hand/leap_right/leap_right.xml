<!--
  LEAP Hand (right) on the project's 6-DoF actuated wrist: the project's own model, written from
  the published kinematics and dimensions of the hand (Shaw, Agarwal, Pathak, RSS 2023; the
  numbers as in MuJoCo Menagerie's leap_hand/right_hand.xml, MIT, itself derived from the dexsuite
  URDF) with primitive collision geometry only. README.md in this folder gives the sources, what
  was simplified and how the model was checked against the reference (check_against_menagerie.py).

  Hand configuration q (22) = the model's joint vector, in this order:
    wrist_x, wrist_y, wrist_z          slides along world x, y, z (m): palm frame origin
    wrist_yaw, wrist_pitch, wrist_roll hinges about z, then the yawed y, then the resulting x (rad)
    ffj0..ffj3, mfj0..mfj3, rfj0..rfj3, thj0..thj3  finger joints (rad)
  Joints are numbered from the palm outwards, so the LEAP order differs from the Allegro's:
    {ff,mf,rf}j0 = LEAP "MCP forward" (flexion, Menagerie *_mcp)   axis +y of the palm frame
    {ff,mf,rf}j1 = LEAP "MCP side"    (ab/adduction, *_rot)        axis +x (palm normal) at j0 = 0
    {ff,mf,rf}j2 = PIP (*_pip), {ff,mf,rf}j3 = DIP (*_dip)         axis +y
    thj0 = th_cmc (axis -z of the palm), thj1 = th_axl (+y), thj2 = th_mcp (+x), thj3 = th_ipl (+x)
  Joint signs and ranges are the reference's: positive values close the hand.

  Palm frame (body "palm"), as for the built-in Allegro model: +z along the fingers, +x out of the
  grasping side, +y towards the thumb; origin on the middle finger's MCP flexion axis, on its
  centre line. The palm is mounted on the last wrist link with Ry(+90 deg), so at q = 0 the palm
  faces down (grasping side towards world -z), the fingers point along world +x and the thumb is
  on the +y side. Unlike the Allegro, the LEAP thumb lies in the palm plane at q = 0, pointing
  along +y with its pad facing the fingers (+z); thj0 swings it in front of the palm.

  Every body frame is parallel to the palm frame at q = 0 and sits on its joint's axis, on the
  finger's centre line (the reference places some frames at the end of the axis; sliding a frame
  along its own hinge axis changes no kinematics). Joints have no pos offset (pytorch-kinematics).

  Contact parameters are the project's (design notes section 9, the Allegro model's): stiff
  contacts everywhere, compliant pads (class "pad") on the fingertip capsules only.
-->
<mujoco model="leap_right_wrist">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="leap">
      <!-- damping: XC330-M288-T at 5 V, stall torque 0.93 N m / no-load speed 81 rpm (8.48 rad/s);
           armature as the Allegro model's (armature 0 jittered, design notes section 9) -->
      <joint damping="0.11" armature="0.001" frictionloss="0"/>
      <!-- kp as Menagerie's leap_hand; force range = XC330-M288-T torque at the LEAP API's 550 mA
           current limit for the full hand: 0.93 N m * 0.55 A / 1.80 A = 0.28 N m -->
      <position kp="3" forcerange="-0.28 0.28"/>
      <geom type="box" density="800" condim="4" friction="1 0.01 0.0001" solref="0.005 1"
            solimp="0.95 0.99 0.001 0.5 2" margin="0" rgba="0.2 0.2 0.2 1" group="3"/>
      <site type="sphere" size="0.002" rgba="1 0.2 0.2 1" group="4"/>
      <default class="pad">
        <!-- mass 0: the link inertial of the distal body holds the fingertip's mass -->
        <geom type="capsule" mass="0" solref="-300 -400" solimp="0.9 0.95 0.001 0.5 2" priority="1"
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
    <body name="wrist_mount" childclass="leap">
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
                    <!-- masses, centres of mass and inertias: the reference's links (dexsuite URDF after
                         drake's fix_inertia), expressed in these frames; 0.746 kg in all -->
                    <inertial pos="-0.0085 -0.006 -0.0424" mass="0.237"
                              fullinertia="4.072e-4 1.922e-4 2.935e-4 6.25e-6 4.4e-7 -3.562e-5"/>
                    <!-- knuckle block (the four MCP-forward motors), palm plate, ring-side heel -->
                    <geom name="palm_knuckles" size="0.017 0.058 0.011" pos="-0.0077 -0.0001 -0.0019"/>
                    <geom name="palm" size="0.0233 0.06 0.02" pos="-0.0074 0.0019 -0.0329"/>
                    <geom name="palm_heel" size="0.023 0.0345 0.02" pos="-0.0072 -0.0246 -0.0729"/>
                    <site name="palm_center" pos="0.0159 0 -0.042"/>
                    <!-- index (first finger) -->
                    <body name="ff_base" pos="0 0.0454 0.0001" gravcomp="1">
                      <inertial pos="-0.0225 -0.0019 0.0339" mass="0.044"
                                fullinertia="1.316e-5 1.74e-5 1.03e-5 -5.1e-7 4.27e-6 1.6e-7"/>
                      <joint name="ffj0" axis="0 1 0" range="-0.314 2.23"/>
                      <geom name="ff_base" size="0.01 0.017 0.013" pos="0 0 0.008"/>
                      <geom name="ff_base_motor" size="0.015 0.01425 0.0225" pos="-0.028 -0.00425 0.0394"/>
                      <body name="ff_proximal" pos="0 0 0.0381" gravcomp="1">
                        <inertial pos="-0.0012 -0.0002 0.0075" mass="0.032" diaginertia="4.885e-6 4.373e-6 3.093e-6"/>
                        <joint name="ffj1" axis="1 0 0" range="-1.047 1.047"/>
                        <geom name="ff_proximal" size="0.011 0.013 0.017" pos="-0.0012 0 0.0075"/>
                        <body name="ff_medial" pos="0.0008 0 0.015" gravcomp="1">
                          <inertial pos="-0.0054 -0.0007 0.0291" mass="0.037"
                                    fullinertia="7.676e-6 8.16e-6 5.999e-6 0 1.174e-6 0"/>
                          <joint name="ffj2" axis="0 1 0" range="-0.506 1.885"/>
                          <geom name="ff_medial" size="0.01 0.017 0.01425" pos="0 0 0.00875"/>
                          <geom name="ff_medial_motor" size="0.017 0.013 0.011" pos="-0.0075 0 0.035"/>
                          <body name="ff_distal" pos="0 0 0.0361" gravcomp="1">
                            <inertial pos="0.0009 -0.0005 0.027" mass="0.016"
                                      fullinertia="3.711e-6 3.024e-6 1.66e-6 0 -1.25e-7 -1.5e-8"/>
                            <joint name="ffj3" axis="0 1 0" range="-0.366 2.042"/>
                            <geom name="ff_distal" size="0.01 0.015 0.0125" pos="0 0 0.0075"/>
                            <body name="ff_tip" gravcomp="1">
                              <geom name="ff_tip" class="pad" size="0.0105 0.00995" pos="0.00085 0 0.02955"/>
                              <site name="ff_pad" pos="0.0082746 0 0.0469246"/>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                    <!-- middle -->
                    <body name="mf_base" pos="0 0 0" gravcomp="1">
                      <inertial pos="-0.0225 -0.0019 0.0339" mass="0.044"
                                fullinertia="1.316e-5 1.74e-5 1.03e-5 -5.1e-7 4.27e-6 1.6e-7"/>
                      <joint name="mfj0" axis="0 1 0" range="-0.314 2.23"/>
                      <geom name="mf_base" size="0.01 0.017 0.013" pos="0 0 0.008"/>
                      <geom name="mf_base_motor" size="0.015 0.01425 0.0225" pos="-0.028 -0.00425 0.0394"/>
                      <body name="mf_proximal" pos="0 0 0.0381" gravcomp="1">
                        <inertial pos="-0.0012 -0.0002 0.0075" mass="0.032" diaginertia="4.885e-6 4.373e-6 3.093e-6"/>
                        <joint name="mfj1" axis="1 0 0" range="-1.047 1.047"/>
                        <geom name="mf_proximal" size="0.011 0.013 0.017" pos="-0.0012 0 0.0075"/>
                        <body name="mf_medial" pos="0.0008 0 0.015" gravcomp="1">
                          <inertial pos="-0.0054 -0.0007 0.0291" mass="0.037"
                                    fullinertia="7.676e-6 8.16e-6 5.999e-6 0 1.174e-6 0"/>
                          <joint name="mfj2" axis="0 1 0" range="-0.506 1.885"/>
                          <geom name="mf_medial" size="0.01 0.017 0.01425" pos="0 0 0.00875"/>
                          <geom name="mf_medial_motor" size="0.017 0.013 0.011" pos="-0.0075 0 0.035"/>
                          <body name="mf_distal" pos="0 0 0.0361" gravcomp="1">
                            <inertial pos="0.0009 -0.0005 0.027" mass="0.016"
                                      fullinertia="3.711e-6 3.024e-6 1.66e-6 0 -1.25e-7 -1.5e-8"/>
                            <joint name="mfj3" axis="0 1 0" range="-0.366 2.042"/>
                            <geom name="mf_distal" size="0.01 0.015 0.0125" pos="0 0 0.0075"/>
                            <body name="mf_tip" gravcomp="1">
                              <geom name="mf_tip" class="pad" size="0.0105 0.00995" pos="0.00085 0 0.02955"/>
                              <site name="mf_pad" pos="0.0082746 0 0.0469246"/>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                    <!-- ring (unused by three-finger grasps; held clear) -->
                    <body name="rf_base" pos="0 -0.0454 0.00001" gravcomp="1">
                      <inertial pos="-0.0225 -0.0019 0.0339" mass="0.044"
                                fullinertia="1.316e-5 1.74e-5 1.03e-5 -5.1e-7 4.27e-6 1.6e-7"/>
                      <joint name="rfj0" axis="0 1 0" range="-0.314 2.23"/>
                      <geom name="rf_base" size="0.01 0.017 0.013" pos="0 0 0.008"/>
                      <geom name="rf_base_motor" size="0.015 0.01425 0.0225" pos="-0.028 -0.00425 0.0394"/>
                      <body name="rf_proximal" pos="0 0 0.0381" gravcomp="1">
                        <inertial pos="-0.0012 -0.0002 0.0075" mass="0.032" diaginertia="4.885e-6 4.373e-6 3.093e-6"/>
                        <joint name="rfj1" axis="1 0 0" range="-1.047 1.047"/>
                        <geom name="rf_proximal" size="0.011 0.013 0.017" pos="-0.0012 0 0.0075"/>
                        <body name="rf_medial" pos="0.0008 0 0.015" gravcomp="1">
                          <inertial pos="-0.0054 -0.0007 0.0291" mass="0.037"
                                    fullinertia="7.676e-6 8.16e-6 5.999e-6 0 1.174e-6 0"/>
                          <joint name="rfj2" axis="0 1 0" range="-0.506 1.885"/>
                          <geom name="rf_medial" size="0.01 0.017 0.01425" pos="0 0 0.00875"/>
                          <geom name="rf_medial_motor" size="0.017 0.013 0.011" pos="-0.0075 0 0.035"/>
                          <body name="rf_distal" pos="0 0 0.03609" gravcomp="1">
                            <inertial pos="0.0009 -0.0005 0.027" mass="0.016"
                                      fullinertia="3.711e-6 3.024e-6 1.66e-6 0 -1.25e-7 -1.5e-8"/>
                            <joint name="rfj3" axis="0 1 0" range="-0.366 2.042"/>
                            <geom name="rf_distal" size="0.01 0.015 0.0125" pos="0 0 0.0075"/>
                            <body name="rf_tip" gravcomp="1">
                              <geom name="rf_tip" class="pad" size="0.0105 0.00995" pos="0.00085 0 0.02955"/>
                              <site name="rf_pad" pos="0.0082746 0 0.0469246"/>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                    <!-- thumb: at q = 0 in the palm plane, pointing along +y, pad facing +z -->
                    <body name="th_base" pos="0.0029 0.0357 -0.0622" gravcomp="1">
                      <!-- centre of mass on the link's box (the reference moved this box, not its inertial) -->
                      <inertial pos="-0.0075 -0.0002 -0.011" mass="0.032" diaginertia="3.093e-6 4.373e-6 4.885e-6"/>
                      <joint name="thj0" axis="0 0 -1" range="-0.349 2.094"/>
                      <geom name="th_base" size="0.017 0.013 0.011" pos="-0.0075 -0.0002 -0.011"/>
                      <body name="th_proximal" pos="0 0.0143 -0.013" gravcomp="1">
                        <inertial pos="0 0.0071 0" mass="0.003" diaginertia="2.152e-7 5.351e-7 6.193e-7"/>
                        <joint name="thj1" axis="0 1 0" range="-0.349 2.094"/>
                        <geom name="th_proximal" size="0.017 0.01175 0.009" pos="0 0.01125 0"/>
                        <body name="th_medial" pos="0 0.017 0" gravcomp="1">
                          <inertial pos="-0.0008 0.0159 -0.0021" mass="0.038"
                                    fullinertia="9.381e-6 4.365e-6 9.814e-6 -3.0e-8 -1.63e-7 1.24e-7"/>
                          <joint name="thj2" axis="1 0 0" range="-0.47 2.443"/>
                          <geom name="th_medial" size="0.017 0.03075 0.01" pos="-0.0005 0.02125 0"/>
                          <body name="th_distal" pos="0 0.0466 0" gravcomp="1">
                            <inertial pos="-0.0003 0.0242 -0.001" mass="0.049"
                                      fullinertia="2.072e-5 4.778e-6 2.048e-5 9.7e-8 -2.06e-7 -1.009e-6"/>
                            <joint name="thj3" axis="1 0 0" range="-1.34 1.88"/>
                            <geom name="th_distal" size="0.012 0.02025 0.01" pos="0.0003 0.01075 0"/>
                            <body name="th_tip" gravcomp="1">
                              <!-- capsule along +y (its local z rotated by -90 deg about x) -->
                              <geom name="th_tip" class="pad" size="0.0105 0.01005" pos="0 0.04155 0.00085"
                                    quat="0.70710678 -0.70710678 0 0"/>
                              <site name="th_pad" pos="0 0.0590246 0.0082746"/>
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
    <!-- boxes that overlap the palm's at their joints (as in the Allegro model) -->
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
    <position name="ffj0" joint="ffj0" class="leap" ctrlrange="-0.314 2.23"/>
    <position name="ffj1" joint="ffj1" class="leap" ctrlrange="-1.047 1.047"/>
    <position name="ffj2" joint="ffj2" class="leap" ctrlrange="-0.506 1.885"/>
    <position name="ffj3" joint="ffj3" class="leap" ctrlrange="-0.366 2.042"/>
    <position name="mfj0" joint="mfj0" class="leap" ctrlrange="-0.314 2.23"/>
    <position name="mfj1" joint="mfj1" class="leap" ctrlrange="-1.047 1.047"/>
    <position name="mfj2" joint="mfj2" class="leap" ctrlrange="-0.506 1.885"/>
    <position name="mfj3" joint="mfj3" class="leap" ctrlrange="-0.366 2.042"/>
    <position name="rfj0" joint="rfj0" class="leap" ctrlrange="-0.314 2.23"/>
    <position name="rfj1" joint="rfj1" class="leap" ctrlrange="-1.047 1.047"/>
    <position name="rfj2" joint="rfj2" class="leap" ctrlrange="-0.506 1.885"/>
    <position name="rfj3" joint="rfj3" class="leap" ctrlrange="-0.366 2.042"/>
    <position name="thj0" joint="thj0" class="leap" ctrlrange="-0.349 2.094"/>
    <position name="thj1" joint="thj1" class="leap" ctrlrange="-0.349 2.094"/>
    <position name="thj2" joint="thj2" class="leap" ctrlrange="-0.47 2.443"/>
    <position name="thj3" joint="thj3" class="leap" ctrlrange="-1.34 1.88"/>
  </actuator>
</mujoco>
