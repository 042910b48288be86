"""One module per ``cshero`` sub-command; each has ``add_arguments(parser)`` and ``main(args)``."""
