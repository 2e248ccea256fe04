"""Backbones: the embedded SmolLM2 is really pre-trained, GPT-2 loads from local folders only,
LoRA adapts exactly the attention projections, and the parameter table of the paper."""
from __future__ import annotations

import os
import re

import pytest
import torch
from transformers import GPT2Config, GPT2Model, LlamaConfig, LlamaModel

from uavdc_core.learn.backbones import (apply_lora, backbone_config, load_backbone, lora_target_modules,
                                  smollm2_folder, smollm2_gguf)
from uavdc_core.learn.crdt import count_parameters, parameter_counts
from uavdc_core.learn.dt import DecisionTransformer


@pytest.fixture(scope="session")
def smollm2(tmp_path_factory):
    """The converted SmolLM2 folder: the persistent cache when $UAVDC_CACHE is set (CI), else a
    cache for this test session (converted once, ~15 s)."""
    with pytest.MonkeyPatch.context() as mp:
        if "UAVDC_CACHE" not in os.environ:
            mp.setenv("UAVDC_CACHE", str(tmp_path_factory.mktemp("uavdc-cache")))
        return smollm2_folder()


def tiny_gpt2_folder(path, n_layer=2):
    torch.manual_seed(0)
    cfg = GPT2Config(n_layer=n_layer, n_embd=32, n_head=2, n_positions=128, vocab_size=64)
    model = GPT2Model(cfg)
    model.save_pretrained(path)
    return model


def test_smollm2_is_pretrained(smollm2):
    from transformers import AutoModelForCausalLM, AutoTokenizer
    gguf = smollm2_gguf()
    tok = AutoTokenizer.from_pretrained(gguf.parent, gguf_file=gguf.name)
    lm = AutoModelForCausalLM.from_pretrained(smollm2).eval()
    ids = tok("The capital of France is", return_tensors="pt")
    with torch.no_grad():
        logits = lm(**ids).logits[0, -1]
    assert tok.decode(int(logits.argmax())) == " Paris"


def test_smollm2_backbone_truncated_and_random_twin(smollm2):
    from transformers import AutoModel
    full = AutoModel.from_pretrained(smollm2)
    model, info = load_backbone("smollm2", n_layers=3)
    assert (info.name, info.family, info.pretrained) == ("smollm2", "llama", True)
    assert (info.n_layers, info.n_layers_full, info.hidden) == (3, 30, 576)
    assert len(model.layers) == 3 and model.config.num_hidden_layers == 3
    w = model.layers[2].self_attn.q_proj.weight
    assert torch.equal(w, full.layers[2].self_attn.q_proj.weight)
    torch.manual_seed(0)
    rand, rinfo = load_backbone("smollm2", n_layers=2, pretrained=False)
    assert not rinfo.pretrained and rinfo.n_layers == 2 and rinfo.n_layers_full == 30
    assert rand.layers[0].self_attn.q_proj.weight.shape == full.layers[0].self_attn.q_proj.weight.shape
    assert not torch.allclose(rand.layers[0].self_attn.q_proj.weight, full.layers[0].self_attn.q_proj.weight)


def test_gpt2_from_local_folder(tmp_path):
    ref = tiny_gpt2_folder(tmp_path / "tiny")
    model, info = load_backbone(str(tmp_path / "tiny"), n_layers=1)
    assert info.pretrained and info.family == "gpt2" and (info.n_layers, info.n_layers_full) == (1, 2)
    assert torch.equal(model.h[0].attn.c_attn.weight, ref.h[0].attn.c_attn.weight)
    assert torch.equal(model.wpe.weight, ref.wpe.weight)


def test_gpt2_missing_weights_says_what_to_provide(tmp_path):
    with pytest.raises(FileNotFoundError) as err:
        load_backbone("gpt2", cache_dir=str(tmp_path / "empty-hf-cache"))
    msg = str(err.value)
    assert "huggingface-cli download gpt2" in msg and "config.json" in msg


def test_random_gpt2_needs_no_weights():
    model, info = load_backbone("random:gpt2-medium", n_layers=1)
    assert not info.pretrained and (info.n_layers, info.n_layers_full, info.hidden) == (1, 24, 1024)


def test_unknown_backbone_raises():
    with pytest.raises(ValueError, match="backbone"):
        load_backbone("not-a-model")
    with pytest.raises(ValueError, match="n_layers"):
        load_backbone("random:gpt2", n_layers=13)


def test_lora_targets_attention_only_gpt2(tmp_path):
    tiny_gpt2_folder(tmp_path / "tiny")
    model, _ = load_backbone(str(tmp_path / "tiny"))
    pattern = lora_target_modules(model.config)
    assert re.fullmatch(pattern, "h.0.attn.c_proj") and re.fullmatch(pattern, "h.11.attn.c_attn")
    assert re.fullmatch(pattern, "h.0.mlp.c_proj") is None
    peft_model = apply_lora(model, 4, 8)
    adapted = {n.rsplit(".lora_A", 1)[0] for n, _ in peft_model.named_parameters() if ".lora_A" in n}
    assert {n.removeprefix("base_model.model.") for n in adapted} == {f"h.{i}.attn.{m}" for i in range(2)
                                                         for m in ("c_attn", "c_proj")}
    assert not any("lora" in n for n, _ in peft_model.named_parameters() if ".mlp." in n)
    layer = peft_model.base_model.model.h[0].attn.c_attn
    assert layer.scaling["default"] == pytest.approx(8 / 4)  # W + (alpha / r) B A


def test_lora_targets_qkvo_llama():
    torch.manual_seed(0)
    cfg = LlamaConfig(hidden_size=32, intermediate_size=64, num_hidden_layers=2, num_attention_heads=4,
                      num_key_value_heads=2, vocab_size=64)
    peft_model = apply_lora(LlamaModel(cfg), 2, 4)
    leaves = {n.split(".lora_A")[0].rsplit(".", 1)[1]
              for n, _ in peft_model.named_parameters() if ".lora_A" in n}
    assert leaves == {"q_proj", "k_proj", "v_proj", "o_proj"}
    assert all(("lora_" in n) == p.requires_grad for n, p in peft_model.named_parameters())


def test_rank_zero_freezes_and_full_trains_everything(tmp_path):
    tiny_gpt2_folder(tmp_path / "tiny")
    frozen, info = load_backbone(str(tmp_path / "tiny"))
    frozen = apply_lora(frozen, 0)
    assert not any(p.requires_grad for p in frozen.parameters())
    dt = DecisionTransformer(frozen, 32, obs_dim=10, info=info)
    trainable = {id(p) for p in dt.parameters() if p.requires_grad}
    assert trainable == {id(p) for p in dt.encoder_parameters() + dt.decoder_parameters()}
    full, _ = load_backbone(str(tmp_path / "tiny"))
    for p in full.parameters():
        p.requires_grad_(False)
    assert all(p.requires_grad for p in apply_lora(full, "full").parameters())
    with pytest.raises(ValueError, match="lora_rank"):
        apply_lora(full, -1)


def test_lora_parameter_table_of_the_paper():
    """Table V: on GPT-2 (124M) with N = 100 devices, LoRA adds r (768 + 2304 + 768 + 768) x 12."""
    counts = {r: count_parameters(GPT2Config(), 100, r) for r in (0, 8, 16, 24, 32)}
    assert counts[0]["lora"] == 0 and counts[0]["backbone"] == 124_439_808
    for r, paper in ((8, 442_368), (16, 884_736), (24, 1_327_104), (32, 1_769_472)):
        assert counts[r]["total"] - counts[0]["total"] == paper
        assert counts[r]["trainable"] - counts[0]["trainable"] == paper
        assert counts[r]["backbone"] == counts[0]["backbone"]
    assert counts[0]["trainable"] == counts[0]["total"] - counts[0]["backbone"]
    full = count_parameters(GPT2Config(), 100, "full")
    assert full["total"] == counts[0]["total"]
    # the token embeddings count in the total, as the paper counts them, but never train (inputs_embeds)
    assert full["token_embeddings"] == counts[0]["token_embeddings"] == 50_257 * 768
    assert full["trainable"] == full["used"] == full["total"] - full["token_embeddings"]


def test_count_parameters_matches_a_real_model(tmp_path):
    cfg = GPT2Config(n_layer=2, n_embd=32, n_head=2, n_positions=128, vocab_size=64)
    counted = count_parameters(cfg, n_devices=5, lora_rank=4, lora_alpha=8, horizon=40,
                               critic_hidden=16, critic_layers=2)
    from uavdc_core.learn.networks import CriticEnsemble
    real = DecisionTransformer(apply_lora(GPT2Model(cfg), 4, 8), 32, obs_dim=12, horizon=40)
    assert counted == parameter_counts(real, CriticEnsemble(12, 3, 2, 16, 2))
    assert backbone_config("gpt2-xl").n_embd == 1600


def test_gpt2_by_name_from_the_hf_cache(tmp_path):
    """A model named "gpt2" is read from the local Hugging Face cache layout, never downloaded."""
    snapshot = tmp_path / "hub" / "models--gpt2" / "snapshots" / "0123abc"
    ref = tiny_gpt2_folder(snapshot)
    (tmp_path / "hub" / "models--gpt2" / "refs").mkdir()
    (tmp_path / "hub" / "models--gpt2" / "refs" / "main").write_text("0123abc")
    model, info = load_backbone("gpt2", cache_dir=str(tmp_path / "hub"))
    assert info.name == "gpt2" and info.pretrained and info.n_layers == 2
    assert torch.equal(model.h[1].mlp.c_proj.weight, ref.h[1].mlp.c_proj.weight)
