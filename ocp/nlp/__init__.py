"""NLP: Ipopt's derivatives assembled per interval, compiled C with its verified cache, scaling, size limits."""
