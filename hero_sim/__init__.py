"""hero_sim: the MuJoCo world of CS-HERO and the robot that lives in it.

Folders by role:

* ``world/``       -- scene assembly, the object catalog and its meshes, placing objects;
* ``senses/``      -- wrist sonar (ray casting), the Table 4 sensing procedures, overhead vision;
* ``hands/``       -- arm kinematics, the Table 5 grasp controllers, the physics referee;
* ``experiments/`` -- scenarios, the MuJoCo probe, the runner, results, recording;
* ``commands/``    -- one module per ``cshero`` sub-command.
"""
