<mujoco model="truth_L3">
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
      <inertial pos="0 0 0.059515153459645087" mass="8.3346972033097835" diaginertia="0.073979795671757109 0.059383541399275937 0.067396772330812829" />
      <site name="pelvis_com" pos="0 0 0.059515153459645087" />
      <site name="pelvis_origin" pos="0 0 0" />
      <geom name="pelvis_solid" type="ellipsoid" size="0.12842721362621415 0.19264082043932124 0.076596079098642314" pos="0 0 0.076596079098642314" zaxis="0 0 0.15319215819728463" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
      <body name="middle_trunk" pos="0 0 0.15319215819728463">
        <joint name="lumbar_flexion" type="hinge" axis="0 1 0" />
        <joint name="lumbar_lateral_bending" type="hinge" axis="-1 0 0" />
        <joint name="lumbar_axial_rotation" type="hinge" axis="0 0 1" />
        <site name="lumbar_centre" pos="0 0 0" />
        <inertial pos="0 0 0.12463287538337744" mass="12.726681140029735" diaginertia="0.15193750764504163 0.095933097996519973 0.1432394443727191" />
        <site name="middle_trunk_com" pos="0 0 0.12463287538337744" />
        <geom name="middle_trunk_solid" type="ellipsoid" size="0.13045900328314389 0.19568850492471584 0.11334382992304243" pos="0 0 0.11334382992304243" zaxis="0 0 0.22668765984608485" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="upper_trunk" pos="0 0 0.22668765984608485">
          <joint name="thoracic_flexion" type="hinge" axis="0 1 0" />
          <joint name="thoracic_lateral_bending" type="hinge" axis="-1 0 0" />
          <joint name="thoracic_axial_rotation" type="hinge" axis="0 0 1" />
          <site name="thoracic_centre" pos="0 0 0" />
          <inertial pos="0 0 0.12371466365398155" mass="13.470694771317472" diaginertia="0.21564442875810452 0.086700959469713526 0.18267664509046691" />
          <site name="upper_trunk_com" pos="0 0 0.12371466365398155" />
          <geom name="upper_trunk_solid" type="ellipsoid" size="0.15201794641239727 0.22802691961859589 0.088354994753593458" pos="0 0 0.088354994753593458" zaxis="0 0 0.17670998950718692" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="head" pos="0 0 0.17670998950718692">
            <joint name="neck_flexion" type="hinge" axis="0 1 0" />
            <joint name="neck_lateral_bending" type="hinge" axis="-1 0 0" />
            <joint name="neck_axial_rotation" type="hinge" axis="0 0 1" />
            <site name="neck_centre" pos="0 0 0" />
            <inertial pos="0 0 0.12551554049396899" mass="4.8421726746299942" diaginertia="0.028036773114651838 0.03030148255945854 0.02080289537347316" />
            <site name="head_com" pos="0 0 0.12551554049396899" />
            <site name="head_end" pos="0 0 0.25113153360137852" />
            <geom name="head_solid" type="ellipsoid" size="0.10156313375701585 0.086328663693463467 0.12556576680068926" pos="0 0 0.12556576680068926" zaxis="0 0 0.25113153360137852" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
          </body>
          <body name="left_upper_arm" pos="0 0.189 0.17648477886272257">
            <joint name="left_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="left_shoulder_adduction" type="hinge" axis="-1 0 0" />
            <joint name="left_shoulder_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.15947104901333331" mass="2.2421259457170879" diaginertia="0.013901471754647475 0.012384418561256336 0.0042725311281381299" />
            <site name="left_upper_arm_com" pos="0 0 -0.15947104901333331" />
            <geom name="left_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.27628386869946869" size="0.049600111407220433" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="left_forearm" pos="-0 -0 -0.27628386869946869">
              <joint name="left_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="left_elbow_adduction" type="hinge" axis="-1 0 0" />
              <joint name="left_elbow_int_rotation" type="hinge" axis="0 0 -1" />
              <site name="left_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.12675759919761986" mass="1.1182859864915808" diaginertia="0.0065422439808674 0.0060311526406796523 0.0012574169570977684" />
              <site name="left_forearm_com" pos="0 0 -0.12675759919761986" />
              <geom name="left_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.27712636466466956" size="0.034975822244721087" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="left_hand" pos="-0 -0 -0.27712636466466956">
                <joint name="left_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="left_wrist_adduction" type="hinge" axis="-1 0 0" />
                <joint name="left_wrist_int_rotation" type="hinge" axis="0 0 -1" />
                <site name="left_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.070405743825387709" mass="0.45077936139214453" diaginertia="0.0014120345103277284 0.00094223830086524285 0.00057572457628912211" />
                <site name="left_hand_com" pos="0 0 -0.070405743825387709" />
                <site name="left_hand_end" pos="-0 -0 -0.089121194715680641" />
                <geom name="left_hand_solid" type="sphere" size="0.046798152164623734" pos="-0 -0 -0.04456059735784032" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
          <body name="right_upper_arm" pos="0 -0.189 0.17648477886272257">
            <joint name="right_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="right_shoulder_adduction" type="hinge" axis="1 0 0" />
            <joint name="right_shoulder_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.17276676539390085" mass="1.9810397013169396" diaginertia="0.014416195358383043 0.012842970912009298 0.0044307282354776783" />
            <site name="right_upper_arm_com" pos="0 0 -0.17276676539390085" />
            <geom name="right_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.29931872036365359" size="0.04479299108677598" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="right_forearm" pos="-0 -0 -0.29931872036365359">
              <joint name="right_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="right_elbow_adduction" type="hinge" axis="1 0 0" />
              <joint name="right_elbow_int_rotation" type="hinge" axis="0 0 1" />
              <site name="right_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.12107947441690001" mass="1.304254669365321" diaginertia="0.0069619243208179889 0.0064180468314094085 0.001338079368581917" />
              <site name="right_forearm_com" pos="0 0 -0.12107947441690001" />
              <geom name="right_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.26471244953410578" size="0.038647769189517719" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="right_hand" pos="-0 -0 -0.26471244953410578">
                <joint name="right_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="right_wrist_adduction" type="hinge" axis="1 0 0" />
                <joint name="right_wrist_int_rotation" type="hinge" axis="0 0 1" />
                <site name="right_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.070405743825387709" mass="0.46087617809374515" diaginertia="0.0014436620754919437 0.00096334309897242116 0.00058861998813638508" />
                <site name="right_hand_com" pos="0 0 -0.070405743825387709" />
                <site name="right_hand_end" pos="-0 -0 -0.089121194715680641" />
                <geom name="right_hand_solid" type="sphere" size="0.047144979452966418" pos="-0 -0 -0.04456059735784032" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="left_thigh" pos="0 0.091966979034318885 0">
        <joint name="left_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="left_hip_adduction" type="hinge" axis="-1 0 0" />
        <joint name="left_hip_int_rotation" type="hinge" axis="0 0 -1" />
        <site name="left_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.18185965009065888" mass="9.7416189796926531" diaginertia="0.20796383865332616 0.20796383865332616 0.042654864440854146" />
        <site name="left_thigh_com" pos="0 0 -0.18185965009065888" />
        <geom name="left_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.44410170962309858" size="0.081546393996129646" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="left_shank" pos="-0 -0 -0.44410170962309858">
          <joint name="left_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="left_knee_valgus" type="hinge" axis="1 0 0" />
          <joint name="left_knee_int_rotation" type="hinge" axis="0 0 -1" />
          <site name="left_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.20396521763736919" mass="3.1425622885769759" diaginertia="0.0426408452552718 0.040958927500643297 0.0070417192431207086" />
          <site name="left_shank_com" pos="0 0 -0.20396521763736919" />
          <geom name="left_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.46408468176875811" size="0.045307880308043454" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="left_foot" pos="-0 -0 -0.46408468176875811">
            <joint name="left_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="left_ankle_inversion" type="hinge" axis="-1 0 0" />
            <joint name="left_ankle_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_ankle_centre" pos="0 0 0" />
            <inertial pos="0.064443463526708794 0 -0.070199999999999999" mass="0.9328318339416708" diaginertia="0.0010213396820248223 0.0039871172225247106 0.0043872570667311071" />
            <site name="left_foot_com" pos="0.064443463526708794 0 -0.070199999999999999" />
            <geom name="left_foot_solid" type="box" pos="0.080053991958644474 0 -0.035099999999999999" size="0.13342331993107412 0.049500000000000002 0.035099999999999999" euler="0 0 0" rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0" group="1" mass="0" />
            <site name="left_heel" pos="-0.053369327972429652 0 -0.070199999999999999" />
            <site name="left_toe" pos="0.21347731188971861 0 -0.070199999999999999" />
            <site name="left_forefoot_medial" pos="0.16010798391728895 -0.049500000000000002 -0.070199999999999999" />
            <site name="left_forefoot_lateral" pos="0.16010798391728895 0.049500000000000002 -0.070199999999999999" />
          </body>
        </body>
      </body>
      <body name="right_thigh" pos="0 -0.075103331649614996 0">
        <joint name="right_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="right_hip_adduction" type="hinge" axis="1 0 0" />
        <joint name="right_hip_int_rotation" type="hinge" axis="0 0 1" />
        <site name="right_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.18312532440830079" mass="11.130515494181656" diaginertia="0.24093288241069513 0.24093288241069513 0.049417050123334437" />
        <site name="right_thigh_com" pos="0 0 -0.18312532440830079" />
        <geom name="right_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.4471924893975599" size="0.086864195730961838" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="right_shank" pos="-0 -0 -0.4471924893975599">
          <joint name="right_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="right_knee_valgus" type="hinge" axis="-1 0 0" />
          <joint name="right_knee_int_rotation" type="hinge" axis="0 0 1" />
          <site name="right_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.20492541733535566" mass="3.1413431884885807" diaginertia="0.04302656994852766 0.041329437739164476 0.0071054179099455852" />
          <site name="right_shank_com" pos="0 0 -0.20492541733535566" />
          <geom name="right_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.46626943648545088" size="0.045192839821287252" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="right_foot" pos="-0 -0 -0.46626943648545088">
            <joint name="right_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="right_ankle_inversion" type="hinge" axis="1 0 0" />
            <joint name="right_ankle_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_ankle_centre" pos="0 0 0" />
            <inertial pos="0.064443463526708794 0 -0.070199999999999999" mass="0.97952058345465676" diaginertia="0.0010724582983141452 0.0041866746459616648 0.004606841710805866" />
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
