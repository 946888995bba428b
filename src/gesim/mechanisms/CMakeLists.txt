# Owned by the mechanisms module; see its sources.
