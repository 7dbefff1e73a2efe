/// @file
/// The English lexicon the grounder consults: Debian's WordNet 3.0 library
/// (libwordnet, data in wordnet-base) behind a small value interface.
/// Private to the translate module.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "selp/translate/grounding.h"

namespace selp::translate::internal {

/// What WordNet knows about one lower-case word.
struct WordSense {
  /// Noun base forms (morphology: "libraries" -> "library", "geese" ->
  /// "goose"), without the word itself.
  std::vector<std::string> bases;
  /// Synsets of the word's two most common noun and adjective senses (so
  /// "theater" and "theatre" share one, "down" and "blue" do not).
  std::vector<long> synsets;
  /// Hypernyms (one and two levels up) of the word's first noun sense:
  /// "bakery" -> shop, mercantile establishment.
  std::vector<long> hypernyms;
  /// The first noun sense lies under location, structure or facility (a
  /// place a robot could be sent to): "area", "nightclub", "kitchen".
  bool place{false};
  /// WordNet knows the word (as any part of speech).
  bool known{false};
  /// Verb base forms of an inflected verb ("granted" -> "grant", "sent" ->
  /// "send", "goes" -> "go"), without the word itself; empty for a word
  /// that is no inflected verb.
  std::vector<std::string> verb_bases;
  /// Verbs WordNet derives the word's two most common noun senses from
  /// ("acknowledgement" -> "acknowledge", "arrival" -> "arrive").
  std::vector<std::string> derived_verbs;
  /// Direct antonyms of the word's two most common adjective senses
  /// ("closed" -> "open", "disengaged" -> "engaged", "inactive" ->
  /// "active").
  std::vector<std::string> antonyms;
};

/// Looks `word` up (lower case, ASCII letters/digits). Answers are cached
/// for the process. Thread safety: safe to call concurrently (the library
/// keeps global state, so every call into it holds one mutex). Without the
/// WordNet data every word is unknown and the grounder uses its rules alone.
WordSense LookUp(const std::string& word);

/// True when the WordNet data could be opened.
bool LexiconAvailable();

/// Whether `a` becomes `b` by at most `limit` insertions, deletions,
/// substitutions or swaps of neighbouring letters.
bool WithinEdits(const std::string& a, const std::string& b, int limit);

/// The reader's keyword a lower-case word no dictionary knows misspells
/// ("eventaully" -> "eventually", "caswe" -> "case"): a word of five
/// letters or more one edit away (two from nine letters) from exactly one
/// keyword; "" for any other word and for a capitalised one that does not
/// open a sentence (a name). A contraction written together that no other
/// word spells is its words ("youre" -> "you are").
std::string KeywordSpelling(const Token& t);

/// The length of the self-correction marker at words[k] ("no wait",
/// "scratch that", "sorry", "I meant", "or rather", "actually",
/// "correction", …), or 0: the lifting grounds nothing the speaker takes
/// back and the reader carries the correction out.
std::size_t CorrectionMarkerAt(std::span<const std::string> words,
                               std::size_t k);

}  // namespace selp::translate::internal
