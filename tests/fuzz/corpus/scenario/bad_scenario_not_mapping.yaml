# bad: not a mapping
- just
- a list
