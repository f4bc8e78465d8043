"""The robot's sensors as the twin models them: IR proximity, line, touch."""
