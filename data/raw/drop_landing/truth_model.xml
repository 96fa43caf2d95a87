<mujoco model="truth_drop_landing">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true" />
  <option timestep="0.001" gravity="0 0 -9.81" integrator="implicitfast" />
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
      <inertial pos="0 0 0.06280313718933761" mass="6.9405019532164216" diaginertia="0.068599625217338769 0.055064881527157848 0.062495351342489819" />
      <site name="pelvis_com" pos="0 0 0.06280313718933761" />
      <site name="pelvis_origin" pos="0 0 0" />
      <geom name="pelvis_solid" type="ellipsoid" size="0.11408556481120741 0.17112834721681111 0.080827718390395889" pos="0 0 0.080827718390395889" zaxis="0 0 0.16165543678079178" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
      <body name="middle_trunk" pos="0 0 0.16165543678079178">
        <joint name="lumbar_flexion" type="hinge" axis="0 1 0" />
        <joint name="lumbar_lateral_bending" type="hinge" axis="-1 0 0" />
        <joint name="lumbar_axial_rotation" type="hinge" axis="0 0 1" />
        <site name="lumbar_centre" pos="0 0 0" />
        <inertial pos="0 0 0.1255846665220986" mass="12.552161591571583" diaginertia="0.15215154279888016 0.096068239448463877 0.14344122651978236" />
        <site name="middle_trunk_com" pos="0 0 0.1255846665220986" />
        <geom name="middle_trunk_solid" type="ellipsoid" size="0.12906953169409588 0.19360429754114383 0.11420940935076265" pos="0 0 0.11420940935076265" zaxis="0 0 0.22841881870152531" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="upper_trunk" pos="0 0 0.22841881870152531">
          <joint name="thoracic_flexion" type="hinge" axis="0 1 0" />
          <joint name="thoracic_lateral_bending" type="hinge" axis="-1 0 0" />
          <joint name="thoracic_axial_rotation" type="hinge" axis="0 0 1" />
          <site name="thoracic_centre" pos="0 0 0" />
          <inertial pos="0 0 0.1269897825226623" mass="10.921217501700811" diaginertia="0.18421055226787125 0.074062806621290972 0.15604838887956718" />
          <site name="upper_trunk_com" pos="0 0 0.1269897825226623" />
          <geom name="upper_trunk_solid" type="ellipsoid" size="0.13510194189414826 0.20265291284122239 0.090694031226012217" pos="0 0 0.090694031226012217" zaxis="0 0 0.18138806245202443" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="head" pos="0 0 0.18138806245202443">
            <joint name="neck_flexion" type="hinge" axis="0 1 0" />
            <joint name="neck_lateral_bending" type="hinge" axis="-1 0 0" />
            <joint name="neck_axial_rotation" type="hinge" axis="0 0 1" />
            <site name="neck_centre" pos="0 0 0" />
            <inertial pos="0 0 0.12412092337736935" mass="5.5784298342884107" diaginertia="0.031586006752050276 0.034137410493221672 0.023436377326366883" />
            <site name="head_com" pos="0 0 0.12412092337736935" />
            <site name="head_end" pos="0 0 0.24834118322802989" />
            <geom name="head_solid" type="ellipsoid" size="0.10962211962623145 0.093178801682296725 0.12417059161401495" pos="0 0 0.12417059161401495" zaxis="0 0 0.24834118322802989" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
          </body>
          <body name="left_upper_arm" pos="0 0.18689999999999998 0.174523836875359">
            <joint name="left_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="left_shoulder_adduction" type="hinge" axis="-1 0 0" />
            <joint name="left_shoulder_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.16029116183802933" mass="1.864338269213188" diaginertia="0.011678335379647098 0.010403890752928822 0.0035892639509696551" />
            <site name="left_upper_arm_com" pos="0 0 -0.16029116183802933" />
            <geom name="left_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.27770471558910143" size="0.04511294137524053" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="left_forearm" pos="-0 -0 -0.27770471558910143">
              <joint name="left_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="left_elbow_adduction" type="hinge" axis="-1 0 0" />
              <joint name="left_elbow_int_rotation" type="hinge" axis="0 0 -1" />
              <site name="left_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.12979187736460471" mass="1.2581792682474195" diaginertia="0.0077172647050546784 0.0071143787270592411 0.0014832555207244479" />
              <site name="left_forearm_com" pos="0 0 -0.12979187736460471" />
              <geom name="left_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.28376011666944623" size="0.036662831218308115" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="left_hand" pos="-0 -0 -0.28376011666944623">
                <joint name="left_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="left_wrist_adduction" type="hinge" axis="-1 0 0" />
                <joint name="left_wrist_int_rotation" type="hinge" axis="0 0 -1" />
                <site name="left_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.069623457782883397" mass="0.38042100262023371" diaginertia="0.0011653081057017298 0.0007775999251222631 0.00047512756274327537" />
                <site name="left_hand_com" pos="0 0 -0.069623457782883397" />
                <site name="left_hand_end" pos="-0 -0 -0.088130959218839747" />
                <geom name="left_hand_solid" type="sphere" size="0.044224424746412701" pos="-0 -0 -0.044065479609419873" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
          <body name="right_upper_arm" pos="0 -0.18689999999999998 0.174523836875359">
            <joint name="right_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="right_shoulder_adduction" type="hinge" axis="1 0 0" />
            <joint name="right_shoulder_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.16232182704060627" mass="1.8988062651456852" diaginertia="0.012197521037832244 0.010866418218757511 0.0037488324430710262" />
            <site name="right_upper_arm_com" pos="0 0 -0.16232182704060627" />
            <geom name="right_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.28122284657069696" size="0.045242379897794636" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="right_forearm" pos="-0 -0 -0.28122284657069696">
              <joint name="right_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="right_elbow_adduction" type="hinge" axis="1 0 0" />
              <joint name="right_elbow_int_rotation" type="hinge" axis="0 0 1" />
              <site name="right_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.12527834232477156" mass="1.161775906389781" diaginertia="0.0066389623470837966 0.0061203152019528419 0.0012760061925495417" />
              <site name="right_forearm_com" pos="0 0 -0.12527834232477156" />
              <geom name="right_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.27389230941139386" size="0.035859289297582288" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="right_hand" pos="-0 -0 -0.27389230941139386">
                <joint name="right_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="right_wrist_adduction" type="hinge" axis="1 0 0" />
                <joint name="right_wrist_int_rotation" type="hinge" axis="0 0 1" />
                <site name="right_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.069623457782883397" mass="0.3780959910018154" diaginertia="0.0011581861148912008 0.00077284748283348837 0.00047222373488939719" />
                <site name="right_hand_com" pos="0 0 -0.069623457782883397" />
                <site name="right_hand_end" pos="-0 -0 -0.088130959218839747" />
                <geom name="right_hand_solid" type="sphere" size="0.04413414539174746" pos="-0 -0 -0.044065479609419873" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="left_thigh" pos="0 0.07841255782222438 0">
        <joint name="left_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="left_hip_adduction" type="hinge" axis="-1 0 0" />
        <joint name="left_hip_int_rotation" type="hinge" axis="0 0 -1" />
        <site name="left_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.17507919921657725" mass="9.2090719582127285" diaginertia="0.18220863443332852 0.18220863443332852 0.037372288624960281" />
        <site name="left_thigh_com" pos="0 0 -0.17507919921657725" />
        <geom name="left_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.42754383203071361" size="0.08080682155782562" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="left_shank" pos="-0 -0 -0.42754383203071361">
          <joint name="left_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="left_knee_valgus" type="hinge" axis="1 0 0" />
          <joint name="left_knee_int_rotation" type="hinge" axis="0 0 -1" />
          <site name="left_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.1928590230495652" mass="3.2505050287291941" diaginertia="0.039433057434654903 0.037877667080134854 0.0065119844058054554" />
          <site name="left_shank_com" pos="0 0 -0.1928590230495652" />
          <geom name="left_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.43881461444724729" size="0.04738766326568053" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="left_foot" pos="-0 -0 -0.43881461444724729">
            <joint name="left_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="left_ankle_inversion" type="hinge" axis="-1 0 0" />
            <joint name="left_ankle_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_ankle_centre" pos="0 0 0" />
            <inertial pos="0.063727425043078698 0 -0.069419999999999996" mass="1.0417762146570408" diaginertia="0.0011154144833810176 0.0043543674795099886 0.0047913638926139999" />
            <site name="left_foot_com" pos="0.063727425043078698 0 -0.069419999999999996" />
            <geom name="left_foot_solid" type="box" pos="0.079164503159103977 0 -0.034709999999999998" size="0.13194083859850661 0.04895 0.034709999999999998" euler="0 0 0" rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0" group="1" mass="0" />
            <site name="left_heel" pos="-0.052776335439402647 0 -0.069419999999999996" />
            <site name="left_toe" pos="0.21110534175761059 0 -0.069419999999999996" />
            <site name="left_forefoot_medial" pos="0.15832900631820795 -0.04895 -0.069419999999999996" />
            <site name="left_forefoot_lateral" pos="0.15832900631820795 0.04895 -0.069419999999999996" />
          </body>
        </body>
      </body>
      <body name="right_thigh" pos="0 -0.093703643407841319 0">
        <joint name="right_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="right_hip_adduction" type="hinge" axis="1 0 0" />
        <joint name="right_hip_int_rotation" type="hinge" axis="0 0 1" />
        <site name="right_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.17510260328995889" mass="9.0491549176451525" diaginertia="0.17909242319832186 0.17909242319832186 0.036733131506785262" />
        <site name="right_thigh_com" pos="0 0 -0.17510260328995889" />
        <geom name="right_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.42760098483506437" size="0.080096783711775185" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="right_shank" pos="-0 -0 -0.42760098483506437">
          <joint name="right_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="right_knee_valgus" type="hinge" axis="-1 0 0" />
          <joint name="right_knee_int_rotation" type="hinge" axis="0 0 1" />
          <site name="right_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.19238713748593708" mass="3.4118906054993379" diaginertia="0.041188582677741857 0.039563947704420989 0.006801892258523296" />
          <site name="right_shank_com" pos="0 0 -0.19238713748593708" />
          <geom name="right_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.43774092715799107" size="0.048609302169130765" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="right_foot" pos="-0 -0 -0.43774092715799107">
            <joint name="right_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="right_ankle_inversion" type="hinge" axis="1 0 0" />
            <joint name="right_ankle_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_ankle_centre" pos="0 0 0" />
            <inertial pos="0.063727425043078698 0 -0.069419999999999996" mass="1.1036736918612062" diaginertia="0.0011816872025954808 0.0046130836586754514 0.0050760443577152013" />
            <site name="right_foot_com" pos="0.063727425043078698 0 -0.069419999999999996" />
            <geom name="right_foot_solid" type="box" pos="0.079164503159103977 0 -0.034709999999999998" size="0.13194083859850661 0.04895 0.034709999999999998" euler="0 0 0" rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0" group="1" mass="0" />
            <site name="right_heel" pos="-0.052776335439402647 0 -0.069419999999999996" />
            <site name="right_toe" pos="0.21110534175761059 0 -0.069419999999999996" />
            <site name="right_forefoot_medial" pos="0.15832900631820795 0.04895 -0.069419999999999996" />
            <site name="right_forefoot_lateral" pos="0.15832900631820795 -0.04895 -0.069419999999999996" />
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
