robot: robots/cruciform.yaml
base: { position: [0, 0, 0] }
head: {}
holder: { pose: { position: [300, 0, 0] } }
tube: { pose: { position: [400, 0, 0] } }
