// placeholder until the CLI smoke tests are written
