# Generators for the project's own assets (the demo robot, clamp models).
