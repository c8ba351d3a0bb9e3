# Board support: the only door to the operating system.
