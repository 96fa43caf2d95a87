<mujoco model="truth_stick_landing">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true" />
  <option timestep="0.001" gravity="0 0 -9.8100000000000005" integrator="implicitfast" />
  <visual>
    <headlight ambient="0.6 0.6 0.6" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1" />
  </visual>
  <default>
    <joint limited="false" damping="0" armature="0" />
    <geom contype="0" conaffinity="0" />
    <site size="0.01" group="3" />
  </default>
  <worldbody>
    <light name="sun" directional="true" pos="0 0 5" dir="0.3 0.3 -1" diffuse="0.5 0.5 0.5" />
    <body name="pelvis" pos="0 0 0">
      <joint name="pelvis_x" type="slide" axis="1 0 0" />
      <joint name="pelvis_y" type="slide" axis="0 1 0" />
      <joint name="pelvis_z" type="slide" axis="0 0 1" />
      <joint name="pelvis_rotation" type="hinge" axis="0 0 1" />
      <joint name="pelvis_tilt" type="hinge" axis="0 1 0" />
      <joint name="pelvis_list" type="hinge" axis="1 0 0" />
      <inertial pos="0 0 0.062639263428250616" mass="8.6769669862640608" diaginertia="0.085315789654543117 0.068482937550159176 0.077724043427791073" />
      <site name="pelvis_com" pos="0 0 0.062639263428250616" />
      <site name="pelvis_origin" pos="0 0 0" />
      <geom name="pelvis_solid" type="ellipsoid" size="0.12772813681095702 0.19159220521643552 0.080616812648971178" pos="0 0 0.080616812648971178" zaxis="0 0 0.16123362529794236" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
      <body name="middle_trunk" pos="0 0 0.16123362529794236">
        <joint name="lumbar_flexion" type="hinge" axis="0 1 0" />
        <joint name="lumbar_lateral_bending" type="hinge" axis="-1 0 0" />
        <joint name="lumbar_axial_rotation" type="hinge" axis="0 0 1" />
        <site name="lumbar_centre" pos="0 0 0" />
        <inertial pos="0 0 0.1273217447260154" mass="12.595512425708167" diaginertia="0.1569298677109327 0.099085266113914203 0.14794600362217988" />
        <site name="middle_trunk_com" pos="0 0 0.1273217447260154" />
        <geom name="middle_trunk_solid" type="ellipsoid" size="0.12840721051856216 0.19261081577784323 0.11578914580394271" pos="0 0 0.11578914580394271" zaxis="0 0 0.23157829160788543" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="upper_trunk" pos="0 0 0.23157829160788543">
          <joint name="thoracic_flexion" type="hinge" axis="0 1 0" />
          <joint name="thoracic_lateral_bending" type="hinge" axis="-1 0 0" />
          <joint name="thoracic_axial_rotation" type="hinge" axis="0 0 1" />
          <site name="thoracic_centre" pos="0 0 0" />
          <inertial pos="0 0 0.12345128211400259" mass="9.8967195101714367" diaginertia="0.15775689887924335 0.063426978264945921 0.13363897779832223" />
          <site name="upper_trunk_com" pos="0 0 0.12345128211400259" />
          <geom name="upper_trunk_solid" type="ellipsoid" size="0.13043924653450861 0.19565886980176292 0.088166891954008439" pos="0 0 0.088166891954008439" zaxis="0 0 0.17633378390801688" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="head" pos="0 0 0.17633378390801688">
            <joint name="neck_flexion" type="hinge" axis="0 1 0" />
            <joint name="neck_lateral_bending" type="hinge" axis="-1 0 0" />
            <joint name="neck_axial_rotation" type="hinge" axis="0 0 1" />
            <site name="neck_centre" pos="0 0 0" />
            <inertial pos="0 0 0.12551554049396899" mass="5.6247300340119279" diaginertia="0.032567876114994315 0.035198591723146003 0.024164910725849614" />
            <site name="head_com" pos="0 0 0.12551554049396899" />
            <site name="head_end" pos="0 0 0.25113153360137852" />
            <geom name="head_solid" type="ellipsoid" size="0.10946286170387443 0.093043432448293259 0.12556576680068926" pos="0 0 0.12556576680068926" zaxis="0 0 0.25113153360137852" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
          </body>
          <body name="left_upper_arm" pos="0 0.189 0.17648477886272257">
            <joint name="left_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="left_shoulder_adduction" type="hinge" axis="-1 0 0" />
            <joint name="left_shoulder_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.16757814499848275" mass="1.8307688993737403" diaginertia="0.012534452206104047 0.011166580438115048 0.0038523861480231633" />
            <site name="left_upper_arm_com" pos="0 0 -0.16757814499848275" />
            <geom name="left_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.29032942653929794" size="0.043722164011527724" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="left_forearm" pos="-0 -0 -0.29032942653929794">
              <joint name="left_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="left_elbow_adduction" type="hinge" axis="-1 0 0" />
              <joint name="left_elbow_int_rotation" type="hinge" axis="0 0 -1" />
              <site name="left_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.12723081308348111" mass="1.0661238359993852" diaginertia="0.0062837384799304084 0.005792842033620996 0.0012077322921216797" />
              <site name="left_forearm_com" pos="0 0 -0.12723081308348111" />
              <geom name="left_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.27816093809243791" size="0.034086795065303162" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="left_hand" pos="-0 -0 -0.27816093809243791">
                <joint name="left_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="left_wrist_adduction" type="hinge" axis="-1 0 0" />
                <joint name="left_wrist_int_rotation" type="hinge" axis="0 0 -1" />
                <site name="left_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.070405743825387709" mass="0.40915134043823997" diaginertia="0.0012816376749401725 0.00085522563105077862 0.00052255826749577749" />
                <site name="left_hand_com" pos="0 0 -0.070405743825387709" />
                <site name="left_hand_end" pos="-0 -0 -0.089121194715680641" />
                <geom name="left_hand_solid" type="sphere" size="0.045310830594224381" pos="-0 -0 -0.04456059735784032" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
          <body name="right_upper_arm" pos="0 -0.189 0.17648477886272257">
            <joint name="right_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="right_shoulder_adduction" type="hinge" axis="1 0 0" />
            <joint name="right_shoulder_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.17226412017028361" mass="1.7564805383217039" diaginertia="0.012707791425319349 0.011321003328132143 0.0039056608820150483" />
            <site name="right_upper_arm_com" pos="0 0 -0.17226412017028361" />
            <geom name="right_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.29844788664290306" size="0.042239408824208853" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="right_forearm" pos="-0 -0 -0.29844788664290306">
              <joint name="right_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="right_elbow_adduction" type="hinge" axis="1 0 0" />
              <joint name="right_elbow_int_rotation" type="hinge" axis="0 0 1" />
              <site name="right_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.12761026079814247" mass="1.3276731537798412" diaginertia="0.0078720566318248256 0.0072570780425580007 0.0015130064737784506" />
              <site name="right_forearm_com" pos="0 0 -0.12761026079814247" />
              <geom name="right_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.27899051333218727" size="0.037982302036570353" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="right_hand" pos="-0 -0 -0.27899051333218727">
                <joint name="right_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="right_wrist_adduction" type="hinge" axis="1 0 0" />
                <joint name="right_wrist_int_rotation" type="hinge" axis="0 0 1" />
                <site name="right_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.070405743825387709" mass="0.37953777977871445" diaginertia="0.0011888752878251214 0.00079332609999809673 0.00048473653890007554" />
                <site name="right_hand_com" pos="0 0 -0.070405743825387709" />
                <site name="right_hand_end" pos="-0 -0 -0.089121194715680641" />
                <geom name="right_hand_solid" type="sphere" size="0.044190172966235321" pos="-0 -0 -0.04456059735784032" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="left_thigh" pos="0 0.088669501107559584 0">
        <joint name="left_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="left_hip_adduction" type="hinge" axis="-1 0 0" />
        <joint name="left_hip_int_rotation" type="hinge" axis="0 0 -1" />
        <site name="left_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.18200887044912709" mass="10.491599478199134" diaginertia="0.22434210751460237 0.22434210751460237 0.046014164031482396" />
        <site name="left_thigh_com" pos="0 0 -0.18200887044912709" />
        <geom name="left_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.4444661061028744" size="0.084592515839666663" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="left_shank" pos="-0 -0 -0.4444661061028744">
          <joint name="left_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="left_knee_valgus" type="hinge" axis="1 0 0" />
          <joint name="left_knee_int_rotation" type="hinge" axis="0 0 -1" />
          <site name="left_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.19660045612560598" mass="2.7858347923934117" diaginertia="0.035119965800506851 0.033734700248940069 0.0057997194360164634" />
          <site name="left_shank_com" pos="0 0 -0.19660045612560598" />
          <geom name="left_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.44732754522322177" size="0.043450549412925074" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="left_foot" pos="-0 -0 -0.44732754522322177">
            <joint name="left_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="left_ankle_inversion" type="hinge" axis="-1 0 0" />
            <joint name="left_ankle_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_ankle_centre" pos="0 0 0" />
            <inertial pos="0.064443463526708794 0 -0.070199999999999999" mass="1.0075484161829953" diaginertia="0.0011031454347572142 0.0043064714308859121 0.0047386610835249247" />
            <site name="left_foot_com" pos="0.064443463526708794 0 -0.070199999999999999" />
            <geom name="left_foot_solid" type="box" pos="0.080053991958644474 0 -0.035099999999999999" size="0.13342331993107412 0.049500000000000002 0.035099999999999999" euler="0 0 0" rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0" group="1" mass="0" />
            <site name="left_heel" pos="-0.053369327972429652 0 -0.070199999999999999" />
            <site name="left_toe" pos="0.21347731188971861 0 -0.070199999999999999" />
            <site name="left_forefoot_medial" pos="0.16010798391728895 -0.049500000000000002 -0.070199999999999999" />
            <site name="left_forefoot_lateral" pos="0.16010798391728895 0.049500000000000002 -0.070199999999999999" />
          </body>
        </body>
      </body>
      <body name="right_thigh" pos="0 -0.10385891181046372 0">
        <joint name="right_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="right_hip_adduction" type="hinge" axis="1 0 0" />
        <joint name="right_hip_int_rotation" type="hinge" axis="0 0 1" />
        <site name="right_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.18470009890256509" mass="10.24450049310534" diaginertia="0.2255843813595122 0.2255843813595122 0.046268963244634947" />
        <site name="right_thigh_com" pos="0 0 -0.18470009890256509" />
        <geom name="right_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.45103809255815647" size="0.08297919111921391" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="right_shank" pos="-0 -0 -0.45103809255815647">
          <joint name="right_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="right_knee_valgus" type="hinge" axis="-1 0 0" />
          <joint name="right_knee_int_rotation" type="hinge" axis="0 0 1" />
          <site name="right_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.1970827105842837" mass="2.9971048398715405" diaginertia="0.037968957461747443 0.03647131680060807 0.0062702025909433228" />
          <site name="right_shank_com" pos="0 0 -0.1970827105842837" />
          <geom name="right_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.44842482499268188" size="0.045012854838530125" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="right_foot" pos="-0 -0 -0.44842482499268188">
            <joint name="right_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="right_ankle_inversion" type="hinge" axis="1 0 0" />
            <joint name="right_ankle_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_ankle_centre" pos="0 0 0" />
            <inertial pos="0.064443463526708794 0 -0.070199999999999999" mass="0.90974747640036224" diaginertia="0.00099606506174158946 0.0038884498784494612 0.0042786876471754848" />
            <site name="right_foot_com" pos="0.064443463526708794 0 -0.070199999999999999" />
            <geom name="right_foot_solid" type="box" pos="0.080053991958644474 0 -0.035099999999999999" size="0.13342331993107412 0.049500000000000002 0.035099999999999999" euler="0 0 0" rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0" group="1" mass="0" />
            <site name="right_heel" pos="-0.053369327972429652 0 -0.070199999999999999" />
            <site name="right_toe" pos="0.21347731188971861 0 -0.070199999999999999" />
            <site name="right_forefoot_medial" pos="0.16010798391728895 0.049500000000000002 -0.070199999999999999" />
            <site name="right_forefoot_lateral" pos="0.16010798391728895 -0.049500000000000002 -0.070199999999999999" />
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
