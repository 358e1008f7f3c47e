%YAML:1.
---h:0
ima-
