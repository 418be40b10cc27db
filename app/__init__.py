"""sph1d explorer: a Panel app that streams the SPH solver's runs into the browser."""
