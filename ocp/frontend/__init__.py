"""Front end: YAML files (located values), problem and config specs, the safe expression compiler, Ipopt options, JSON Schema."""
