"""cslearn: cost-sensitive learning of classification knowledge (Tan, 1993).

Pure learning: features, partial examples, the Table 1 framework, CS-ID3, CS-IBL, and
the ID3 / IBL baselines. Imports numpy only; never the simulator.
"""
