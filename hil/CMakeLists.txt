# hil: see the issue that builds it.
