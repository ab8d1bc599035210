"""Real wheel-rail geometry: profile data, fitting, rigid contact, EN 15302 conicity."""
