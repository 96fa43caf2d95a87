<mujoco model="truth_L2">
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
      <inertial pos="0 0 0.062510479200134639" mass="7.437334307153832" diaginertia="0.072826786167450516 0.058458021302727592 0.066346362305326881" />
      <site name="pelvis_com" pos="0 0 0.062510479200134639" />
      <site name="pelvis_origin" pos="0 0 0" />
      <geom name="pelvis_solid" type="ellipsoid" size="0.11837450155129504 0.17756175232694257 0.08045106718164044" pos="0 0 0.08045106718164044" zaxis="0 0 0.16090213436328088" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
      <body name="middle_trunk" pos="0 0 0.16090213436328088">
        <joint name="lumbar_flexion" type="hinge" axis="0 1 0" />
        <joint name="lumbar_lateral_bending" type="hinge" axis="-1 0 0" />
        <joint name="lumbar_axial_rotation" type="hinge" axis="0 0 1" />
        <site name="lumbar_centre" pos="0 0 0" />
        <inertial pos="0 0 0.12527280445934155" mass="11.656675963793584" diaginertia="0.1405959884741364 0.088772081030296449 0.13254720037344073" />
        <site name="middle_trunk_com" pos="0 0 0.12527280445934155" />
        <geom name="middle_trunk_solid" type="ellipsoid" size="0.12453509140676663 0.18680263711014994 0.11392579525222042" pos="0 0 0.11392579525222042" zaxis="0 0 0.22785159050444084" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="upper_trunk" pos="0 0 0.22785159050444084">
          <joint name="thoracic_flexion" type="hinge" axis="0 1 0" />
          <joint name="thoracic_lateral_bending" type="hinge" axis="-1 0 0" />
          <joint name="thoracic_axial_rotation" type="hinge" axis="0 0 1" />
          <site name="thoracic_centre" pos="0 0 0" />
          <inertial pos="0 0 0.12703942945889432" mass="10.781555486530729" diaginertia="0.18199706356580062 0.073172862024298083 0.1541732989810311" />
          <site name="upper_trunk_com" pos="0 0 0.12703942945889432" />
          <geom name="upper_trunk_solid" type="ellipsoid" size="0.13420907922097536 0.20131361883146304 0.090729488258030511" pos="0 0 0.090729488258030511" zaxis="0 0 0.18145897651606102" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="head" pos="0 0 0.18145897651606102">
            <joint name="neck_flexion" type="hinge" axis="0 1 0" />
            <joint name="neck_lateral_bending" type="hinge" axis="-1 0 0" />
            <joint name="neck_axial_rotation" type="hinge" axis="0 0 1" />
            <site name="neck_centre" pos="0 0 0" />
            <inertial pos="0 0 0.12202899770246985" mass="4.4919236415761015" diaginertia="0.024583924122392589 0.026569724874951312 0.018240929485578816" />
            <site name="head_com" pos="0 0 0.12202899770246985" />
            <site name="head_end" pos="0 0 0.2441556576680069" />
            <geom name="head_solid" type="ellipsoid" size="0.099208610526223942 0.084327318947290342 0.12207782883400345" pos="0 0 0.12207782883400345" zaxis="0 0 0.2441556576680069" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
          </body>
          <body name="left_upper_arm" pos="0 0.18375 0.17158242389431361">
            <joint name="left_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="left_shoulder_adduction" type="hinge" axis="-1 0 0" />
            <joint name="left_shoulder_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.16159964483938544" mass="1.4995451475111612" diaginertia="0.0095472308729988731 0.008505351470619529 0.0029342821977660074" />
            <site name="left_upper_arm_com" pos="0 0 -0.16159964483938544" />
            <geom name="left_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.27997166465589995" size="0.040295184372856799" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="left_forearm" pos="-0 -0 -0.27997166465589995">
              <joint name="left_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="left_elbow_adduction" type="hinge" axis="-1 0 0" />
              <joint name="left_elbow_int_rotation" type="hinge" axis="0 0 -1" />
              <site name="left_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.12433679942775448" mass="1.1513211273827684" diaginertia="0.0064806965361940277 0.0059744133881304536 0.0012455875602081588" />
              <site name="left_forearm_com" pos="0 0 -0.12433679942775448" />
              <geom name="left_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.27183384221196866" size="0.035832481838681207" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="left_hand" pos="-0 -0 -0.27183384221196866">
                <joint name="left_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="left_wrist_adduction" type="hinge" axis="-1 0 0" />
                <joint name="left_wrist_int_rotation" type="hinge" axis="0 0 -1" />
                <site name="left_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.068450028719126935" mass="0.38863483001030569" diaginertia="0.0011506787538911269 0.00076783788638173445 0.00046916278120929633" />
                <site name="left_hand_com" pos="0 0 -0.068450028719126935" />
                <site name="left_hand_end" pos="-0 -0 -0.086645605973578399" />
                <geom name="left_hand_solid" type="sphere" size="0.044540450352396718" pos="-0 -0 -0.043322802986789199" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
          <body name="right_upper_arm" pos="0 -0.18375 0.17158242389431361">
            <joint name="right_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="right_shoulder_adduction" type="hinge" axis="1 0 0" />
            <joint name="right_shoulder_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.16420897800249001" mass="1.5454506836926811" diaginertia="0.010159820206129494 0.0090510895652291343 0.0031225577300808458" />
            <site name="right_upper_arm_com" pos="0 0 -0.16420897800249001" />
            <geom name="right_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.28449233888165287" size="0.040580995982860163" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="right_forearm" pos="-0 -0 -0.28449233888165287">
              <joint name="right_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="right_elbow_adduction" type="hinge" axis="1 0 0" />
              <joint name="right_elbow_int_rotation" type="hinge" axis="0 0 1" />
              <site name="right_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.12243333322576355" mass="1.0998461297886224" diaginertia="0.0060028448819179018 0.0055338923260959414 0.0011537446428817469" />
              <site name="right_forearm_com" pos="0 0 -0.12243333322576355" />
              <geom name="right_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.26767235073406986" size="0.035293491410781586" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="right_hand" pos="-0 -0 -0.26767235073406986">
                <joint name="right_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="right_wrist_adduction" type="hinge" axis="1 0 0" />
                <joint name="right_wrist_int_rotation" type="hinge" axis="0 0 1" />
                <site name="right_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.068450028719126935" mass="0.44197666559461313" diaginertia="0.0013086144615547673 0.00087322700523577673 0.00053355743141828319" />
                <site name="right_hand_com" pos="0 0 -0.068450028719126935" />
                <site name="right_hand_end" pos="-0 -0 -0.086645605973578399" />
                <geom name="right_hand_solid" type="sphere" size="0.046491527025014995" pos="-0 -0 -0.043322802986789199" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="left_thigh" pos="0 0.07904122775826479 0">
        <joint name="left_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="left_hip_adduction" type="hinge" axis="-1 0 0" />
        <joint name="left_hip_int_rotation" type="hinge" axis="0 0 -1" />
        <site name="left_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.17238423494887958" mass="9.8905130687447897" diaginertia="0.18971335150084181 0.18971335150084181 0.038911559544629035" />
        <site name="left_thigh_com" pos="0 0 -0.17238423494887958" />
        <geom name="left_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.42096272270788665" size="0.084395250162120003" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="left_shank" pos="-0 -0 -0.42096272270788665">
          <joint name="left_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="left_knee_valgus" type="hinge" axis="1 0 0" />
          <joint name="left_knee_int_rotation" type="hinge" axis="0 0 -1" />
          <site name="left_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.19598510726784821" mass="2.4334506139669143" diaginertia="0.030485853822096353 0.029283375341629225 0.0050344410908571349" />
          <site name="left_shank_com" pos="0 0 -0.19598510726784821" />
          <geom name="left_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.4459274340565374" size="0.040673316551650282" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="left_foot" pos="-0 -0 -0.4459274340565374">
            <joint name="left_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="left_ankle_inversion" type="hinge" axis="-1 0 0" />
            <joint name="left_ankle_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_ankle_centre" pos="0 0 0" />
            <inertial pos="0.06265336731763356 0 -0.068250000000000005" mass="0.77039461883939464" diaginertia="0.00079728056052488425 0.003112432729286302 0.0034247908260996419" />
            <site name="left_foot_com" pos="0.06265336731763356 0 -0.068250000000000005" />
            <geom name="left_foot_solid" type="box" pos="0.077830269959793252 0 -0.034125000000000003" size="0.1297171165996554 0.048125000000000001 0.034125000000000003" euler="0 0 0" rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0" group="1" mass="0" />
            <site name="left_heel" pos="-0.051886846639862164 0 -0.068250000000000005" />
            <site name="left_toe" pos="0.20754738655944865 0 -0.068250000000000005" />
            <site name="left_forefoot_medial" pos="0.1556605399195865 -0.048125000000000001 -0.068250000000000005" />
            <site name="left_forefoot_lateral" pos="0.1556605399195865 0.048125000000000001 -0.068250000000000005" />
          </body>
        </body>
      </body>
      <body name="right_thigh" pos="0 -0.099459031609397411 0">
        <joint name="right_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="right_hip_adduction" type="hinge" axis="1 0 0" />
        <joint name="right_hip_int_rotation" type="hinge" axis="0 0 1" />
        <site name="right_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.17800240403359274" mass="9.8794549549104858" diaginertia="0.20205458258315498 0.20205458258315498 0.041442833934725518" />
        <site name="right_thigh_com" pos="0 0 -0.17800240403359274" />
        <geom name="right_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.43468230533233876" size="0.083006275219253689" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="right_shank" pos="-0 -0 -0.43468230533233876">
          <joint name="right_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="right_knee_valgus" type="hinge" axis="-1 0 0" />
          <joint name="right_knee_int_rotation" type="hinge" axis="0 0 1" />
          <site name="right_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.19861743598372672" mass="2.5858750163858182" diaginertia="0.033271467498638033 0.031959113778314306 0.005494457990441899" />
          <site name="right_shank_com" pos="0 0 -0.19861743598372672" />
          <geom name="right_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.45191680542372403" size="0.041649034042394027" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="right_foot" pos="-0 -0 -0.45191680542372403">
            <joint name="right_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="right_ankle_inversion" type="hinge" axis="1 0 0" />
            <joint name="right_ankle_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_ankle_centre" pos="0 0 0" />
            <inertial pos="0.06265336731763356 0 -0.068250000000000005" mass="0.94604774411820947" diaginertia="0.00097906379051579439 0.0038220801265420501 0.0042056571474881456" />
            <site name="right_foot_com" pos="0.06265336731763356 0 -0.068250000000000005" />
            <geom name="right_foot_solid" type="box" pos="0.077830269959793252 0 -0.034125000000000003" size="0.1297171165996554 0.048125000000000001 0.034125000000000003" euler="0 0 0" rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0" group="1" mass="0" />
            <site name="right_heel" pos="-0.051886846639862164 0 -0.068250000000000005" />
            <site name="right_toe" pos="0.20754738655944865 0 -0.068250000000000005" />
            <site name="right_forefoot_medial" pos="0.1556605399195865 0.048125000000000001 -0.068250000000000005" />
            <site name="right_forefoot_lateral" pos="0.1556605399195865 -0.048125000000000001 -0.068250000000000005" />
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
