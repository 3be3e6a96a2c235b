# protocol: see the issue that builds it.
