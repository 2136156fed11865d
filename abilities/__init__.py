"""abilities package: the ability registry (`abilities.registry`), services and backends."""

from abilities.registry import REGISTRY, Ability, AbilityParam, AbilityRegistry

__all__ = ["REGISTRY", "Ability", "AbilityParam", "AbilityRegistry"]
