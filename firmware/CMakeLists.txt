# firmware: see the issue that builds it.
