# basestation: see the issue that builds it.
