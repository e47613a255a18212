"""The LLM side: request/response types, scripted LLMs, recorded replay, real-model clients."""
