"""One module per subcommand, each a plain function the tests call directly."""
