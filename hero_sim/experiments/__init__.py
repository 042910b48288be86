"""Running experiments: scenarios, the MuJoCo probe, the runner, results, recording."""
