"""Table-driven domains: the simple example of section 2.1.1 and the synthetic domain of 2.3."""
