# Owned by the linalg module; see its sources.
