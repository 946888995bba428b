# Owned by the kinematics module; see its sources.
