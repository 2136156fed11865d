"""`aaplan` subcommands, one module each (see `planning.cli`)."""
