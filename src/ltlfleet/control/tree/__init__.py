"""The local sampling tree of Algorithm 1: steering, geometric checks, the tree itself."""
