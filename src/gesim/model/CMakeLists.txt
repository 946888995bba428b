# Owned by the model module; see its sources.
