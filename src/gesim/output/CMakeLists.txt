# Owned by the output module; see its sources.
