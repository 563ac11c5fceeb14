robot: &r robots/cruciform.yaml
base: &b { position: [198.2, 0, 1320.2], rpy_deg: [0, 103.47, 0] }
head: *b
holder: *b
tube: *r
