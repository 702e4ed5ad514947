"""Development harnesses: the controller against the PyBullet plant without the buses."""
