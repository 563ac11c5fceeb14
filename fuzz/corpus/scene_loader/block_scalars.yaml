robot: |
  robots/cruciform.yaml
base: >
  not a pose
