;;; RUTH layer for Festival 2.5: loaded once into the persistent Festival process.
;;;
;;; It realises ToBI marks with Festival's own tobi_rules (Jilka, Moehler and Dogil, the
;;; rules the paper cites), works around four defects of stock Festival 2.5 (see
;;; docs/festival.md) and prints the timed utterance as tab-separated lines for Python.
;;;
;;; User text never reaches this file as code: the Python side sends words and values
;;; only as escaped string literals inside a quoted list, and `Utterance` does not
;;; evaluate its argument.

(require 'tobi_rules)

;;; --- Defects 1 and 2: the stock Intonation returns a CART tree instead of the
;;; utterance when accents are pre-specified, and the C++ drops accents on words whose
;;; first stressed syllable is not their first syllable.  Replace it: the accent goes on
;;; the word's first syllable with stress 1 (else its first syllable), the tone on its
;;; last syllable (%H on its first); on one syllable the tone goes before the accent, as
;;; the C++ orders them.

(define (ruth_add_intevent utt syl label)
  (let ((ie (utt.relation.append utt 'IntEvent (list label))))
    (if (not (item.relation syl 'Intonation))
        (utt.relation.append utt 'Intonation syl))
    (item.relation.append_daughter syl 'Intonation ie)
    ie))

(define (ruth_accent_syllable syls)
  (let ((found nil))
    (mapcar
     (lambda (s)
       (if (and (not found) (string-equal "1" (item.feat s 'stress)))
           (set! found s)))
     syls)
    (if found found (car syls))))

(define (ruth_tone_syllable w syls)
  ;; An initial boundary tone (%H) opens its phrase; every other tone closes one.
  (if (string-equal "%H" (item.feat w 'tone)) (car syls) (car (last syls))))

(define (ruth_word_intevents utt w)
  (let ((syls (item.relation.daughters w 'SylStructure)))
    (if syls
        (let ((asyl (ruth_accent_syllable syls))
              (tsyl (ruth_tone_syllable w syls)))
          (mapcar
           (lambda (s)
             (if (and (equal? s tsyl) (item.feat.present w 'tone))
                 (ruth_add_intevent utt s (item.feat w 'tone)))
             (if (and (equal? s asyl) (item.feat.present w 'accent))
                 (ruth_add_intevent utt s (item.feat w 'accent))))
           syls)))))

(define (Intonation utt)
  (utt.relation.create utt 'IntEvent)
  (utt.relation.create utt 'Intonation)
  (mapcar (lambda (w) (ruth_word_intevents utt w)) (utt.relation.items utt 'Word))
  utt)

;;; --- Defect 4: dense markups abort with "Int Target General: targets out of order".
;;; Sort each syllable's targets and drop any not after the last one kept; the dropped
;;; ones are reported to Python (RUTH DROP lines).

(defvar ruth_last_target_time -1.0)
(defvar ruth_dropped_targets nil)

(define (ruth_insert_target tg sorted)
  (cond
   ((null sorted) (list tg))
   ((< (car tg) (car (car sorted))) (cons tg sorted))
   (t (cons (car sorted) (ruth_insert_target tg (cdr sorted))))))

(define (ruth_sort_targets targets)
  (let ((sorted nil))
    (mapcar (lambda (tg) (set! sorted (ruth_insert_target tg sorted))) targets)
    sorted))

(define (ruth_tobi_f0_targets utt syl)
  (let ((kept nil))
    (mapcar
     (lambda (tg)
       (if (> (car tg) ruth_last_target_time)
           (begin
             (set! kept (cons tg kept))
             (set! ruth_last_target_time (car tg)))
           (set! ruth_dropped_targets (cons tg ruth_dropped_targets))))
     (ruth_sort_targets (tobi_f0_targets utt syl)))
    (reverse kept)))

;;; --- Voices.  Defect 3: a plain Words utterance segfaults in the default phrasing;
;;; setup_tobi_f0_method switches to ToBI phrasing (breaks from the tones), avoiding it.

(define (ruth_select_voice name)
  (cond
   ((string-equal name "kal") (voice_kal_diphone))
   ((string-equal name "ked") (voice_ked_diphone))
   ((string-equal name "slt") (voice_cmu_us_slt_arctic_hts))
   (t (error "RUTH: unknown voice")))
  (setup_tobi_f0_method)
  (set! int_general_params (list (list 'targ_func ruth_tobi_f0_targets)))
  t)

(defvar ruth_current_voice "")

(define (ruth_use_voice name topline baseline)
  (if (not (string-equal name ruth_current_voice))
      (begin
        (ruth_select_voice name)
        (set! ruth_current_voice name)))
  (Parameter.set 'Default_Topline topline)
  (Parameter.set 'Default_Start_Baseline baseline)
  t)

;;; --- Read-back: one tab-separated line per item, each tagged with the request id.

(defvar ruth_id "none")
;;; Items are numbered from 1 through the feature ruth_i (0 reads as "none").

(define (ruth_number_items utt relation)
  (let ((n 0))
    (mapcar
     (lambda (item) (set! n (+ n 1)) (item.set_feat item 'ruth_i n))
     (utt.relation.items utt relation))
    n))

(define (ruth_dump_words utt)
  (mapcar
   (lambda (w)
     (format t "RUTH\t%s\tWORD\t%s\t%s\t%s\t%s\n" ruth_id (item.name w)
             (item.feat w 'word_start) (item.feat w 'word_end) (item.feat w 'pbreak)))
   (utt.relation.items utt 'Word)))

(define (ruth_dump_syllables utt)
  (mapcar
   (lambda (s)
     (format t "RUTH\t%s\tSYL\t%s\t%s\t%s\t%s\n" ruth_id
             (item.feat s 'R:SylStructure.parent.ruth_i) (item.feat s 'stress)
             (item.feat s 'syllable_start) (item.feat s 'syllable_end)))
   (utt.relation.items utt 'Syllable)))

(define (ruth_dump_segments utt)
  (mapcar
   (lambda (p)
     (format t "RUTH\t%s\tSEG\t%s\t%s\t%s\t%s\n" ruth_id (item.name p)
             (item.feat p 'R:SylStructure.parent.ruth_i)
             (item.feat p 'segment_start) (item.feat p 'end)))
   (utt.relation.items utt 'Segment)))

(define (ruth_dump_events utt)
  (mapcar
   (lambda (e)
     (format t "RUTH\t%s\tEVENT\t%s\t%s\n" ruth_id (item.name e)
             (item.feat e 'R:Intonation.parent.ruth_i)))
   (utt.relation.items utt 'IntEvent)))

(define (ruth_dump_targets utt)
  (mapcar
   (lambda (tg)
     (if (item.feat.present tg 'f0)
         (format t "RUTH\t%s\tTARGET\t%s\t%s\n" ruth_id (item.feat tg 'pos) (item.feat tg 'f0))))
   (utt.relation.items utt 'Target))
  (mapcar
   (lambda (tg) (format t "RUTH\t%s\tDROP\t%s\t%s\n" ruth_id (car tg) (car (cdr tg))))
   ruth_dropped_targets))

(define (ruth_dump utt)
  (ruth_number_items utt 'Word)
  (ruth_number_items utt 'Syllable)
  (ruth_dump_words utt)
  (ruth_dump_syllables utt)
  (ruth_dump_segments utt)
  (ruth_dump_events utt)
  (ruth_dump_targets utt)
  (let ((info (wave.info (utt.wave utt))))
    (format t "RUTH\t%s\tWAVE\t%s\t%s\n" ruth_id
            (car (cdr (assoc 'sample_rate info))) (car (cdr (assoc 'num_samples info))))))

;;; --- Requests.  Python writes (ruth_begin "id"), then e.g.
;;; (ruth_synth "voice" topline baseline "wav" '(words)), then (ruth_end): an error in
;;; the middle call still lets ruth_end print the request's END line.

(define (ruth_begin id)
  (set! ruth_id id))

(define (ruth_reset_targets)
  (set! ruth_last_target_time -1.0)
  (set! ruth_dropped_targets nil))

;; A word with an apostrophe that the lexicon has no pronunciation for is said without the
;; apostrophe: a possessive as its plural (cat's -> cats, John's -> johns), o'clock -> oclock
;; (which the lexicon has), ma'am -> maam. Festival's letter-to-sound rules give such a word
;; no syllables, and utt.synth then stops ("wrong type of argument to get_c_val"). Words the
;; lexicon has (didn't, it's, he's, I'm) are said as they are.
(define (ruth_without_apostrophes name)
  (if (string-matches name ".*'.*")
      (ruth_without_apostrophes (string-append (string-before name "'") (string-after name "'")))
      name))

(define (ruth_say_as name)
  (if (and (string-matches name ".*'.*")
           (null (car (cdr (cdr (lex.lookup name nil))))))
      (ruth_without_apostrophes name)
      name))

(define (ruth_synth voice topline baseline wavfile words)
  (ruth_reset_targets)
  (ruth_use_voice voice topline baseline)
  (let ((utt (eval (list 'Utterance 'Words
                         (mapcar (lambda (w) (cons (ruth_say_as (car w)) (cdr w))) words)))))
    (utt.synth utt)
    ;; The HTS voice re-times every segment as it synthesises, after the F0 targets were
    ;; placed: place them again on the final timing (which Praat then imposes).
    (if (string-equal voice "slt")
        (begin (ruth_reset_targets) (Int_Targets utt)))
    (utt.wave.rescale utt 0.9 t)
    (utt.save.wave utt wavfile 'riff)
    (ruth_dump utt)
    (format t "RUTH\t%s\tOK\n" ruth_id)))

(define (ruth_end)
  (format t "\nRUTH\t%s\tEND\n" ruth_id)
  (fflush nil))

(format t "RUTH\tready\tEND\n")
(fflush nil)
