# Joint limits of the inverse kinematics from keypoints (aclmoments.estimation.inverse_kinematics),
# degrees, [lower, upper] per coordinate of each joint in its Cardan order (conventions:
# positive = the positive clinical angle on both sides). Generous ranges of motion of active
# movement plus a margin (hip, knee, ankle after the AAOS normative ranges, spine and neck after
# the usual goniometric ranges); they keep the fit out of anatomically impossible solutions
# (a knee bent backwards), not out of the motion. The root has no limits.
lumbar: [[-45, 90], [-45, 45], [-50, 50]]
thoracic: [[-45, 90], [-45, 45], [-50, 50]]
neck: [[-70, 90], [-60, 60], [-90, 90]]
hip: [[-45, 150], [-60, 45], [-70, 70]]
knee: [[-20, 165], [-30, 30], [-50, 50]]
ankle: [[-75, 60], [-50, 50], [-50, 50]]
shoulder: [[-90, 200], [-150, 70], [-110, 110]]
elbow: [[-20, 165], [-40, 40], [-110, 110]]
wrist: [[-95, 95], [-50, 50], [-110, 110]]
