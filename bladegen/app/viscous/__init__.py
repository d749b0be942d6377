"""The viscous stage: [viscous] inputs, the one-way march or the coupled solution, boundary_layer.png and the stage's reuse."""
