"""The robot's hands: arm kinematics, the Table 5 grasp controllers, the physics referee."""
