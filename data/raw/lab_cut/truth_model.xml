<mujoco model="truth_lab_cut">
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
      <inertial pos="0 0 0.063254332459855636" mass="7.5838297916672799" diaginertia="0.076039161003290875 0.061036592821098849 0.069272886952853288" />
      <site name="pelvis_com" pos="0 0 0.063254332459855636" />
      <site name="pelvis_origin" pos="0 0 0" />
      <geom name="pelvis_solid" type="ellipsoid" size="0.11882972057962532 0.17824458086943798 0.08140840728424148" pos="0 0 0.08140840728424148" zaxis="0 0 0.16281681456848296" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
      <body name="middle_trunk" pos="0 0 0.16281681456848296">
        <joint name="lumbar_flexion" type="hinge" axis="0 1 0" />
        <joint name="lumbar_lateral_bending" type="hinge" axis="-1 0 0" />
        <joint name="lumbar_axial_rotation" type="hinge" axis="0 0 1" />
        <site name="lumbar_centre" pos="0 0 0" />
        <inertial pos="0 0 0.12372302452354612" mass="11.416628676575785" diaginertia="0.13431469733918297 0.084806083908625055 0.12662549831277528" />
        <site name="middle_trunk_com" pos="0 0 0.12372302452354612" />
        <geom name="middle_trunk_solid" type="ellipsoid" size="0.12401563911475424 0.18602345867213138 0.11251639189118419" pos="0 0 0.11251639189118419" zaxis="0 0 0.22503278378236838" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="upper_trunk" pos="0 0 0.22503278378236838">
          <joint name="thoracic_flexion" type="hinge" axis="0 1 0" />
          <joint name="thoracic_lateral_bending" type="hinge" axis="-1 0 0" />
          <joint name="thoracic_axial_rotation" type="hinge" axis="0 0 1" />
          <site name="thoracic_centre" pos="0 0 0" />
          <inertial pos="0 0 0.11856876169389893" mass="12.214192532986395" diaginertia="0.17960202097350236 0.072209922745416821 0.15214441120438188" />
          <site name="upper_trunk_com" pos="0 0 0.11856876169389893" />
          <geom name="upper_trunk_solid" type="ellipsoid" size="0.14786237974632807 0.22179356961949209 0.084679875513425901" pos="0 0 0.084679875513425901" zaxis="0 0 0.1693597510268518" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="head" pos="0 0 0.1693597510268518">
            <joint name="neck_flexion" type="hinge" axis="0 1 0" />
            <joint name="neck_lateral_bending" type="hinge" axis="-1 0 0" />
            <joint name="neck_axial_rotation" type="hinge" axis="0 0 1" />
            <site name="neck_centre" pos="0 0 0" />
            <inertial pos="0 0 0.12551554049396899" mass="4.9811626236243711" diaginertia="0.028841541950259321 0.031171257719989128 0.021400022646947629" />
            <site name="head_com" pos="0 0 0.12551554049396899" />
            <site name="head_end" pos="0 0 0.25113153360137852" />
            <geom name="head_solid" type="ellipsoid" size="0.10301045767364565 0.087558889022598799 0.12556576680068926" pos="0 0 0.12556576680068926" zaxis="0 0 0.25113153360137852" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
          </body>
          <body name="left_upper_arm" pos="0 0.189 0.17648477886272257">
            <joint name="left_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="left_shoulder_adduction" type="hinge" axis="-1 0 0" />
            <joint name="left_shoulder_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.17136187014437038" mass="1.8755474595398254" diaginertia="0.013427449251478107 0.01196212564218168 0.0041268432516331117" />
            <site name="left_upper_arm_com" pos="0 0 -0.17136187014437038" />
            <geom name="left_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.29688473690985862" size="0.043762337167630304" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="left_forearm" pos="-0 -0 -0.29688473690985862">
              <joint name="left_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="left_elbow_adduction" type="hinge" axis="-1 0 0" />
              <joint name="left_elbow_int_rotation" type="hinge" axis="0 0 -1" />
              <site name="left_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.1277791950699704" mass="1.2496396597081452" diaginertia="0.0074290099418691715 0.0068486429212319183 0.0014278530581666995" />
              <site name="left_forearm_com" pos="0 0 -0.1277791950699704" />
              <geom name="left_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.27935984930032881" size="0.036824835900163409" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="left_hand" pos="-0 -0 -0.27935984930032881">
                <joint name="left_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="left_wrist_adduction" type="hinge" axis="-1 0 0" />
                <joint name="left_wrist_int_rotation" type="hinge" axis="0 0 -1" />
                <site name="left_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.070405743825387709" mass="0.46633525069655746" diaginertia="0.0014607622348376374 0.00097475388600953936 0.00059559218458184659" />
                <site name="left_hand_com" pos="0 0 -0.070405743825387709" />
                <site name="left_hand_end" pos="-0 -0 -0.089121194715680641" />
                <geom name="left_hand_solid" type="sphere" size="0.047330393192741453" pos="-0 -0 -0.04456059735784032" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
          <body name="right_upper_arm" pos="0 -0.189 0.17648477886272257">
            <joint name="right_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="right_shoulder_adduction" type="hinge" axis="1 0 0" />
            <joint name="right_shoulder_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.17229627941308087" mass="1.8854312987353248" diaginertia="0.013645818360328582 0.012156664356684964 0.0041939576429331216" />
            <site name="right_upper_arm_com" pos="0 0 -0.17229627941308087" />
            <geom name="right_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.29850360258676523" size="0.04375835444519563" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="right_forearm" pos="-0 -0 -0.29850360258676523">
              <joint name="right_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="right_elbow_adduction" type="hinge" axis="1 0 0" />
              <joint name="right_elbow_int_rotation" type="hinge" axis="0 0 1" />
              <site name="right_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.13105036071342385" mass="1.0872131084528167" diaginertia="0.0067985604730923929 0.0062674452481478841 0.0013066808953810345" />
              <site name="right_forearm_com" pos="0 0 -0.13105036071342385" />
              <geom name="right_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.28651150134111031" size="0.033916944747980127" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="right_hand" pos="-0 -0 -0.28651150134111031">
                <joint name="right_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="right_wrist_adduction" type="hinge" axis="1 0 0" />
                <joint name="right_wrist_int_rotation" type="hinge" axis="0 0 1" />
                <site name="right_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.070405743825387709" mass="0.49741670976960622" diaginertia="0.0015581227100531481 0.0010397216811076943 0.00063528867778423143" />
                <site name="right_hand_com" pos="0 0 -0.070405743825387709" />
                <site name="right_hand_end" pos="-0 -0 -0.089121194715680641" />
                <geom name="right_hand_solid" type="sphere" size="0.048359390737250388" pos="-0 -0 -0.04456059735784032" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="left_thigh" pos="0 0.095310568712301535 0">
        <joint name="left_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="left_hip_adduction" type="hinge" axis="-1 0 0" />
        <joint name="left_hip_int_rotation" type="hinge" axis="0 0 -1" />
        <site name="left_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.18232706227305695" mass="10.49945829254187" diaginertia="0.22529582584426128 0.22529582584426128 0.046209778453344348" />
        <site name="left_thigh_com" pos="0 0 -0.18232706227305695" />
        <geom name="left_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.44524313131393634" size="0.084550318180619838" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="left_shank" pos="-0 -0 -0.44524313131393634">
          <joint name="left_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="left_knee_valgus" type="hinge" axis="1 0 0" />
          <joint name="left_knee_int_rotation" type="hinge" axis="0 0 -1" />
          <site name="left_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.1984860799933468" mass="3.8965724314978298" diaginertia="0.050069418443304932 0.048094489397232452 0.0082684755715646489" />
          <site name="left_shank_com" pos="0 0 -0.1984860799933468" />
          <geom name="left_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.45161792945016338" size="0.05114300041203701" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="left_foot" pos="-0 -0 -0.45161792945016338">
            <joint name="left_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="left_ankle_inversion" type="hinge" axis="-1 0 0" />
            <joint name="left_ankle_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_ankle_centre" pos="0 0 0" />
            <inertial pos="0.064443463526708794 0 -0.070199999999999999" mass="1.1514984739342031" diaginertia="0.0012607535918350379 0.0049217439093326067 0.0054156811906290606" />
            <site name="left_foot_com" pos="0.064443463526708794 0 -0.070199999999999999" />
            <geom name="left_foot_solid" type="box" pos="0.080053991958644474 0 -0.035099999999999999" size="0.13342331993107412 0.049500000000000002 0.035099999999999999" euler="0 0 0" rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0" group="1" mass="0" />
            <site name="left_heel" pos="-0.053369327972429652 0 -0.070199999999999999" />
            <site name="left_toe" pos="0.21347731188971861 0 -0.070199999999999999" />
            <site name="left_forefoot_medial" pos="0.16010798391728895 -0.049500000000000002 -0.070199999999999999" />
            <site name="left_forefoot_lateral" pos="0.16010798391728895 0.049500000000000002 -0.070199999999999999" />
          </body>
        </body>
      </body>
      <body name="right_thigh" pos="0 -0.10088917451914776 0">
        <joint name="right_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="right_hip_adduction" type="hinge" axis="1 0 0" />
        <joint name="right_hip_int_rotation" type="hinge" axis="0 0 1" />
        <site name="right_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.17846540717872827" mass="11.302509045679056" diaginertia="0.23236298203231043 0.23236298203231043 0.047659302520295682" />
        <site name="right_thigh_com" pos="0 0 -0.17846540717872827" />
        <geom name="right_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.43581296014341459" size="0.088668176115158925" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="right_shank" pos="-0 -0 -0.43581296014341459">
          <joint name="right_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="right_knee_valgus" type="hinge" axis="-1 0 0" />
          <joint name="right_knee_int_rotation" type="hinge" axis="0 0 1" />
          <site name="right_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.206358204593971" mass="3.6862888083571406" diaginertia="0.051199123151504655 0.04917963423813046 0.0084550352735393783" />
          <site name="right_shank_com" pos="0 0 -0.206358204593971" />
          <geom name="right_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.46952947575420023" size="0.04878582598460255" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="right_foot" pos="-0 -0 -0.46952947575420023">
            <joint name="right_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="right_ankle_inversion" type="hinge" axis="1 0 0" />
            <joint name="right_ankle_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_ankle_centre" pos="0 0 0" />
            <inertial pos="0.064443463526708794 0 -0.070199999999999999" mass="1.2062758362338024" diaginertia="0.0013207282751140496 0.0051558737456894399 0.005673307872203946" />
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
