"""Names the session state and the page share (neither imports the other)."""

BODIES = ("projectile", "layer1", "layer2", "layer3")
BODY_TITLES = {"projectile": "Projectile", "layer1": "Target layer 1", "layer2": "Target layer 2",
               "layer3": "Target layer 3"}
