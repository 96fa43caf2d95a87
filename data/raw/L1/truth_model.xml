<mujoco model="truth_L1">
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
      <inertial pos="0 0 0.057378784144507207" mass="9.6794142592173724" diaginertia="0.079858278717305914 0.064102196514912557 0.072752164027611588" />
      <site name="pelvis_com" pos="0 0 0.057378784144507207" />
      <site name="pelvis_origin" pos="0 0 0" />
      <geom name="pelvis_solid" type="ellipsoid" size="0.14095315251610635 0.21142972877415953 0.073846569040549814" pos="0 0 0.073846569040549814" zaxis="0 0 0.14769313808109963" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
      <body name="middle_trunk" pos="0 0 0.14769313808109963">
        <joint name="lumbar_flexion" type="hinge" axis="0 1 0" />
        <joint name="lumbar_lateral_bending" type="hinge" axis="-1 0 0" />
        <joint name="lumbar_axial_rotation" type="hinge" axis="0 0 1" />
        <site name="lumbar_centre" pos="0 0 0" />
        <inertial pos="0 0 0.12863398032135673" mass="14.919306570454278" diaginertia="0.18973378042793299 0.11979760385148781 0.17887196985437401" />
        <site name="middle_trunk_com" pos="0 0 0.12863398032135673" />
        <geom name="middle_trunk_solid" type="ellipsoid" size="0.13903663452709833 0.20855495179064748 0.11698252120894574" pos="0 0 0.11698252120894574" zaxis="0 0 0.23396504241789148" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="upper_trunk" pos="0 0 0.23396504241789148">
          <joint name="thoracic_flexion" type="hinge" axis="0 1 0" />
          <joint name="thoracic_lateral_bending" type="hinge" axis="-1 0 0" />
          <joint name="thoracic_axial_rotation" type="hinge" axis="0 0 1" />
          <site name="thoracic_centre" pos="0 0 0" />
          <inertial pos="0 0 0.13742802355980904" mass="15.38222908507745" diaginertia="0.30386156172465223 0.12216911468204492 0.2574071168334004" />
          <site name="upper_trunk_com" pos="0 0 0.13742802355980904" />
          <geom name="upper_trunk_solid" type="ellipsoid" size="0.15412831838795812 0.23119247758193717 0.098148852706619799" pos="0 0 0.098148852706619799" zaxis="0 0 0.1962977054132396" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="head" pos="0 0 0.1962977054132396">
            <joint name="neck_flexion" type="hinge" axis="0 1 0" />
            <joint name="neck_lateral_bending" type="hinge" axis="-1 0 0" />
            <joint name="neck_axial_rotation" type="hinge" axis="0 0 1" />
            <site name="neck_centre" pos="0 0 0" />
            <inertial pos="0 0 0.12900208328546814" mass="6.2922963369817086" diaginertia="0.038485343642567477 0.041594050941996516 0.028555589258954354" />
            <site name="head_com" pos="0 0 0.12900208328546814" />
            <site name="head_end" pos="0 0 0.25810740953475014" />
            <geom name="head_solid" type="ellipsoid" size="0.11420126867224134 0.097071078371405134 0.12905370476737507" pos="0 0 0.12905370476737507" zaxis="0 0 0.25810740953475014" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
          </body>
          <body name="left_upper_arm" pos="0 0.19425000000000001 0.18138713383113153">
            <joint name="left_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="left_shoulder_adduction" type="hinge" axis="-1 0 0" />
            <joint name="left_shoulder_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.17496273153031375" mass="2.3355468716044125" diaginertia="0.017430777661972072 0.015528574975659726 0.0053572414103228187" />
            <site name="left_upper_arm_com" pos="0 0 -0.17496273153031375" />
            <geom name="left_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.3031232354995041" size="0.048329810680708671" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="left_forearm" pos="-0 -0 -0.3031232354995041">
              <joint name="left_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="left_elbow_adduction" type="hinge" axis="-1 0 0" />
              <joint name="left_elbow_int_rotation" type="hinge" axis="0 0 -1" />
              <site name="left_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.12938088467373823" mass="1.4113892358868108" diaginertia="0.0086022661903467478 0.0079302423757758398 0.0016533524901920123" />
              <site name="left_forearm_com" pos="0 0 -0.12938088467373823" />
              <geom name="left_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.28286157558753439" size="0.038892587415129569" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="left_hand" pos="-0 -0 -0.28286157558753439">
                <joint name="left_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="left_wrist_adduction" type="hinge" axis="-1 0 0" />
                <joint name="left_wrist_int_rotation" type="hinge" axis="0 0 -1" />
                <site name="left_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.072361458931648484" mass="0.43895223251702137" diaginertia="0.0014524359702878273 0.00096919784236854751 0.00059219734182485329" />
                <site name="left_hand_com" pos="0 0 -0.072361458931648484" />
                <site name="left_hand_end" pos="-0 -0 -0.091596783457782882" />
                <geom name="left_hand_solid" type="sphere" size="0.046385237501000987" pos="-0 -0 -0.045798391728891441" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
          <body name="right_upper_arm" pos="0 -0.19425000000000001 0.18138713383113153">
            <joint name="right_shoulder_flexion" type="hinge" axis="0 -1 0" />
            <joint name="right_shoulder_adduction" type="hinge" axis="1 0 0" />
            <joint name="right_shoulder_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_shoulder_centre" pos="0 0 0" />
            <inertial pos="0 0 -0.17853924834183069" mass="2.5153972363752568" diaginertia="0.019548392874323233 0.017415097036366921 0.0060080773125836288" />
            <site name="right_upper_arm_com" pos="0 0 -0.17853924834183069" />
            <geom name="right_upper_arm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.30931955707177877" size="0.049651230270580146" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
            <body name="right_forearm" pos="-0 -0 -0.30931955707177877">
              <joint name="right_elbow_flexion" type="hinge" axis="0 -1 0" />
              <joint name="right_elbow_adduction" type="hinge" axis="1 0 0" />
              <joint name="right_elbow_int_rotation" type="hinge" axis="0 0 1" />
              <site name="right_elbow_centre" pos="0 0 0" />
              <inertial pos="0 0 -0.1305752971357361" mass="1.372510545420111" diaginertia="0.0085204705385138416 0.0078548367407993928 0.0016376313951163245" />
              <site name="right_forearm_com" pos="0 0 -0.1305752971357361" />
              <geom name="right_forearm_solid" type="capsule" fromto="0 0 0 -0 -0 -0.2854728839871799" size="0.038177354251671729" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
              <body name="right_hand" pos="-0 -0 -0.2854728839871799">
                <joint name="right_wrist_flexion" type="hinge" axis="0 -1 0" />
                <joint name="right_wrist_adduction" type="hinge" axis="1 0 0" />
                <joint name="right_wrist_int_rotation" type="hinge" axis="0 0 1" />
                <site name="right_wrist_centre" pos="0 0 0" />
                <inertial pos="0 0 -0.072361458931648484" mass="0.49589471333933638" diaginertia="0.0016408512493479423 0.0010949257131112027 0.0006690193358412067" />
                <site name="right_hand_com" pos="0 0 -0.072361458931648484" />
                <site name="right_hand_end" pos="-0 -0 -0.091596783457782882" />
                <geom name="right_hand_solid" type="sphere" size="0.048310016965049038" pos="-0 -0 -0.045798391728891441" rgba="0.85 0.7 0.6 1" contype="0" conaffinity="0" group="1" mass="0" />
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="left_thigh" pos="0 0.080328494180172738 0">
        <joint name="left_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="left_hip_adduction" type="hinge" axis="-1 0 0" />
        <joint name="left_hip_int_rotation" type="hinge" axis="0 0 -1" />
        <site name="left_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.18232717161018408" mass="13.323090427063777" diaginertia="0.28588525016705785 0.28588525016705785 0.05863710090408307" />
        <site name="left_thigh_com" pos="0 0 -0.18232717161018408" />
        <geom name="left_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.44524339831546783" size="0.095243239253660308" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="left_shank" pos="-0 -0 -0.44524339831546783">
          <joint name="left_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="left_knee_valgus" type="hinge" axis="1 0 0" />
          <joint name="left_knee_int_rotation" type="hinge" axis="0 0 -1" />
          <site name="left_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.19992200655063469" mass="3.4084846905169828" diaginertia="0.0444336751715333 0.042681041359351593 0.0073377875983656193" />
          <site name="left_shank_com" pos="0 0 -0.19992200655063469" />
          <geom name="left_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.45488511160553968" size="0.047660679153965504" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="left_foot" pos="-0 -0 -0.45488511160553968">
            <joint name="left_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="left_ankle_inversion" type="hinge" axis="-1 0 0" />
            <joint name="left_ankle_int_rotation" type="hinge" axis="0 0 -1" />
            <site name="left_ankle_centre" pos="0 0 0" />
            <inertial pos="0.066233559735784042 0 -0.072150000000000006" mass="1.3059684531720896" diaginertia="0.0015104208786600904 0.0058963978434945323 0.0064881496237396133" />
            <site name="left_foot_com" pos="0.066233559735784042 0 -0.072150000000000006" />
            <geom name="left_foot_solid" type="box" pos="0.08227771395749571 0 -0.036075000000000003" size="0.13712952326249284 0.050875000000000004 0.036075000000000003" euler="0 0 0" rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0" group="1" mass="0" />
            <site name="left_heel" pos="-0.05485180930499714 0 -0.072150000000000006" />
            <site name="left_toe" pos="0.21940723721998856 0 -0.072150000000000006" />
            <site name="left_forefoot_medial" pos="0.16455542791499142 -0.050875000000000004 -0.072150000000000006" />
            <site name="left_forefoot_lateral" pos="0.16455542791499142 0.050875000000000004 -0.072150000000000006" />
          </body>
        </body>
      </body>
      <body name="right_thigh" pos="0 -0.097141179647722009 0">
        <joint name="right_hip_flexion" type="hinge" axis="0 -1 0" />
        <joint name="right_hip_adduction" type="hinge" axis="1 0 0" />
        <joint name="right_hip_int_rotation" type="hinge" axis="0 0 1" />
        <site name="right_hip_centre" pos="0 0 0" />
        <inertial pos="0 0 -0.18507021879715263" mass="13.367678374138217" diaginertia="0.29553780839081745 0.29553780839081745 0.06061690934197337" />
        <site name="right_thigh_com" pos="0 0 -0.18507021879715263" />
        <geom name="right_thigh_solid" type="capsule" fromto="0 0 0 -0 -0 -0.45194192624457297" size="0.094692829083797322" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
        <body name="right_shank" pos="-0 -0 -0.45194192624457297">
          <joint name="right_knee_flexion" type="hinge" axis="0 1 0" />
          <joint name="right_knee_valgus" type="hinge" axis="-1 0 0" />
          <joint name="right_knee_int_rotation" type="hinge" axis="0 0 1" />
          <site name="right_knee_centre" pos="0 0 0" />
          <inertial pos="0 0 -0.2017855192923938" mass="3.6198905549026263" diaginertia="0.048073430893034966 0.046177231217328356 0.0079388577167209366" />
          <site name="right_shank_com" pos="0 0 -0.2017855192923938" />
          <geom name="right_shank_solid" type="capsule" fromto="0 0 0 -0 -0 -0.45912518610328507" size="0.048889160008802807" rgba="0.55 0.6 0.75 1" contype="0" conaffinity="0" group="1" mass="0" />
          <body name="right_foot" pos="-0 -0 -0.45912518610328507">
            <joint name="right_ankle_dorsiflexion" type="hinge" axis="0 -1 0" />
            <joint name="right_ankle_inversion" type="hinge" axis="1 0 0" />
            <joint name="right_ankle_int_rotation" type="hinge" axis="0 0 1" />
            <site name="right_ankle_centre" pos="0 0 0" />
            <inertial pos="0.066233559735784042 0 -0.072150000000000006" mass="1.1319504133325489" diaginertia="0.0013091599063917879 0.0051107130190665368 0.0056236148970649829" />
            <site name="right_foot_com" pos="0.066233559735784042 0 -0.072150000000000006" />
            <geom name="right_foot_solid" type="box" pos="0.08227771395749571 0 -0.036075000000000003" size="0.13712952326249284 0.050875000000000004 0.036075000000000003" euler="0 0 0" rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0" group="1" mass="0" />
            <site name="right_heel" pos="-0.05485180930499714 0 -0.072150000000000006" />
            <site name="right_toe" pos="0.21940723721998856 0 -0.072150000000000006" />
            <site name="right_forefoot_medial" pos="0.16455542791499142 0.050875000000000004 -0.072150000000000006" />
            <site name="right_forefoot_lateral" pos="0.16455542791499142 -0.050875000000000004 -0.072150000000000006" />
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
