"""The robot's senses: wrist sonar, the Table 4 sensing procedures, overhead vision."""
