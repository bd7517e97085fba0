"""siftqual."""
