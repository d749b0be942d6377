"""Reading solved cases back: `compare` across cases and `report`'s HTML page."""
